"""stackjax: relational SAC with hindsight relabelling for block stacking on MJX
(Li et al., ICRA 2020, https://arxiv.org/abs/1912.11032).

Importing the package sets one XLA:CPU flag before JAX compiles anything
(`stackjax.xla_cpu`): without it MJX can deadlock on CPU hosts with few cores.
"""

from stackjax import xla_cpu

xla_cpu.add_scheduler_flag()
