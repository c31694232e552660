# The device calls of 2026-12-25, forty-sixth session, code of 5a5052d, tree trimmed
# (bash experiments/gpu_trim.sh on). Device seconds 1,633 of 1,800, all on one NVIDIA H100
# 80GB HBM3 (81,559 MiB, driver 580.178.04), warm from the first call to the last; given back
# after call 5 with 167 s left.
# Versions (card.txt): JAX 0.11.2, mujoco 4.0.1, mujoco-mjx 3.17.0, warp-lang 1.18.0, flax 0.12.8, optax 0.2.9.
# Wheels: ../shared/gpu/fetch-wheels.sh tyro==1.0.17 docstring-parser==0.17.0 typeguard==4.4.4 tensorboardX==2.6.5
# (less mujoco_studio, pyopengl, glfw); .wp/pa* = split -b 62M of warp_lang-1.18.0-py3-none-manylinux_2_28_x86_64.whl,
# joined and installed by experiments/gpu_wheels.sh once all three are in /tmp/wp/.
# The carried runs, R=experiments/results/curriculum_arms_h200_2026-12-25, R3=experiments/results/open_s2_cpu_2026-12-25:
#   rm -rf gpu_carry && mkdir -p gpu_carry/open-s2 gpu_carry/s2-p05 && tar -czf gpu_carry/open-s2/run.tgz -C $R3/open-s2 run
#   tar -czf gpu_carry/s2-p05/run.tgz -C experiments/results/s2_p05_cpu_2026-12-25/s2-p05 run
#   for a in u64 b1024; do rm -rf /tmp/$a && mkdir -p /tmp/$a gpu_carry/$a && cp -r $R/open-s2/run /tmp/$a/ && rm -rf /tmp/$a/run/checkpoints/6374400 && tar -czf gpu_carry/$a/run.tgz -C /tmp/$a run; done
# call 1, carry [".wp/paaa"], cold start:
mkdir -p /tmp/wp && cp .wp/paaa /tmp/wp/ && nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv
# call 2, carry [".wp/paab"]:
mkdir -p /tmp/wp && cp .wp/paab /tmp/wp/
# call 3, carry [".wp/paac", ".whl", "gpu_carry"], 555 s; calls 4 (MINUTES=7.4, 561 s) and 5 (MINUTES=6.3,
# 444 s) the same without the first line's copy, carry [".whl"], the machine warm (the arms' runs
# under /tmp/arms and the compile cache went on):
mkdir -p /tmp/wp && cp .wp/paac /tmp/wp/
S2="--blocks 6 --impl warp --finger-open 0.035 --eval-every 200000 --placed-start-prob 1.0"
S0="--blocks 6 --impl warp --finger-open 0.035 --eval-every 200000"
MINUTES=7.8 bash experiments/gpu_train_arms.sh scratch "s2-p05: $S0 --placed-start-prob 0.5 --learning-rate 1e-4" "open-s2: $S0 --placed-start-prob 0.5 --tau 0.005 --opening.steps 5000000 --seed 2" "u64: $S2 --tau 0.005 --opening.steps 8000000 --opening.updates-per-step 64 --opening.batch-size 1024 --seed 2" "b1024: $S2 --tau 0.005 --opening.steps 8000000 --opening.batch-size 1024 --seed 2"
# (The code of 5a5052d has no --pick-and-place-placed-start-prob: every stage took --placed-start-prob.)
# Each arm's run dir here is call 5's run.tgz, unpacked, keeping only this session's part (the
# metrics and train.log after the carried run's) and these checkpoints: s2-p05 its tower-3 and
# tower-4 ends (17,085,600, 18,314,400) and its last (19,044,000); open-s2 its tower-2 and tower-3
# ends (7,298,400, 8,936,800) and its last (9,167,200); u64 and b1024 their stage-2 ends
# (5,939,200; 8,396,800) only.
# Afterwards, on the 2-core CPU (Python 3.11, JAX 0.10.2 CPU; 100 episodes, seed 1, the averaged actor):
# python experiments/failure_modes.py --checkpoint s2-p05/run/checkpoints/17085600 --cases tower:3 --episodes 100 --seed 1 --out-dir failure_modes_tower3/s2-p05_17085600
# python experiments/failure_modes.py --checkpoint open-s2/run/checkpoints/8936800 --cases tower:3 --episodes 100 --seed 1 --out-dir failure_modes_tower3/open-s2_8936800
# python -m stackjax.evaluate --checkpoint s2-p05/run/checkpoints/18314400 --task tower --blocks 4 --episodes 100 --seed 1 --json > eval_s2-p05_18314400_tower4.json
# python -m stackjax.evaluate --checkpoint open-s2/run/checkpoints/7298400 --task tower --blocks 2 --episodes 100 --seed 1 --json > eval_open-s2_7298400_tower2.json
# python -m stackjax.evaluate --checkpoint u64/run/checkpoints/5939200 --task pick_and_place --blocks 2 --episodes 100 --seed 1 --json > eval_u64_5939200.json
# python -m stackjax.evaluate --checkpoint b1024/run/checkpoints/8396800 --task pick_and_place --blocks 2 --episodes 100 --seed 1 --json > eval_b1024_8396800.json
# JAX_PLATFORMS=cpu python -m stackjax.plot /work/runs/g46/c5/{open-s2,s2-p05,u64,b1024}/run --out curves.png
# (call 5's whole runs, as carried: each curve starts where its carried metrics began.)
