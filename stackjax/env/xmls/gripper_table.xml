<!-- Fetch-style two-finger gripper over a table. stackjax/env/scene.py adds the cubes.
     The gripper is a Cartesian body on three slide joints driven by stiff position
     servos: the same role as the original's mocap weld (SPEC section 1) with fewer
     degrees of freedom and no equality constraint. Collision bits: 1 table, 2 cube,
     4 finger pad; pads touch cubes and the table, never each other. Joints carry no
     limits: the servos' ctrlrange bounds the targets (the fingers' is set from
     PhysicsConfig.finger_open in scene.py), and the JAX implementation
     would pay for every limit row on every step. -->
<mujoco model="stackjax">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" integrator="Euler" cone="pyramidal" solver="Newton"
          iterations="4" ls_iterations="8"/>
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>
  <default>
    <default class="pad">
      <geom type="box" size="0.012 0.005 0.02" condim="4" friction="1 0.05 0.01"
            contype="4" conaffinity="3" rgba="0.3 0.3 0.3 1"/>
    </default>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.55 0.45 0.35" rgb2="0.5 0.4 0.3"
             width="256" height="256"/>
    <material name="table" texture="grid" texrepeat="4 4"/>
  </asset>
  <worldbody>
    <light pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <camera name="front" pos="0.9 0 0.6" xyaxes="0 1 0 -0.5 0 0.87" fovy="45"/>
    <!-- The table top is a plane at z = 0 (half-size 0.25 x 0.35 drawn, infinite in
         collision): a cube pushed past the edge stays at table height. -->
    <geom name="table" type="plane" size="0.25 0.35 0.05" material="table"
          contype="1" conaffinity="0" condim="3"/>
    <body name="gripper" pos="0 0 0">
      <joint name="grip_x" type="slide" axis="1 0 0"/>
      <joint name="grip_y" type="slide" axis="0 1 0"/>
      <joint name="grip_z" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0.05" mass="0.5" diaginertia="0.001 0.001 0.001"/>
      <site name="grip" pos="0 0 0" size="0.005" rgba="1 0 0 0.5"/>
      <geom name="palm" type="box" pos="0 0 0.045" size="0.02 0.06 0.01"
            contype="0" conaffinity="0" rgba="0.2 0.2 0.2 1"/>
      <body name="finger_left">
        <joint name="finger_left" type="slide" axis="0 1 0"/>
        <inertial pos="0 0.005 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
        <geom name="pad_left" class="pad" pos="0 0.005 0"/>
      </body>
      <body name="finger_right">
        <joint name="finger_right" type="slide" axis="0 -1 0"/>
        <inertial pos="0 -0.005 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
        <geom name="pad_right" class="pad" pos="0 -0.005 0"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <!-- The fingers move as one, as a parallel jaw's linkage makes them: a held cube
         cannot swing between two independent servos. -->
    <joint joint1="finger_left" joint2="finger_right"/>
  </equality>
  <actuator>
    <position name="grip_x" joint="grip_x" kp="3000" kv="80" ctrlrange="-0.25 0.25" forcerange="-40 40"/>
    <position name="grip_y" joint="grip_y" kp="3000" kv="80" ctrlrange="-0.35 0.35" forcerange="-40 40"/>
    <position name="grip_z" joint="grip_z" kp="3000" kv="80" ctrlrange="0.02 0.6" forcerange="-40 40"/>
    <position name="finger_left" joint="finger_left" kp="300" kv="6" ctrlrange="0 0.035" forcerange="-10 10"/>
    <position name="finger_right" joint="finger_right" kp="300" kv="6" ctrlrange="0 0.035" forcerange="-10 10"/>
  </actuator>
</mujoco>
