"""Every inverse kinematics solution of a serial arm: ``rlns.solve_ik`` (docs/ik.md).

::

    from rlns import solve_ik
    r = solve_ik("puma560", T)                          # T: 4x4 pose of the end frame
    r.q, r.fk_error, r.status                           # (k, n) sorted, (k, 2), "solved"
    solve_ik("panda", T, fixed={"panda_joint7": 0.3})   # lock joints by name or index
    solve_ik("ur5", Ts)                                 # (m, 4, 4): a list of m results
    self_motion("panda", T, m=61)                       # 7 joints: branches over joint 7

Private modules: ``_targets`` (the poses), ``_arm`` (the robot and its locked joints),
``_kernel`` (the compiled Levenberg-Marquardt polish), ``_solve`` (random starts and
restarts), ``_result`` (the answer), ``_family`` (the self-motion of a redundant arm).
"""

from rlns.ik._family import Branch, SelfMotion, self_motion
from rlns.ik._result import IKResult
from rlns.ik._solve import solve_ik

__all__ = ["Branch", "IKResult", "SelfMotion", "self_motion", "solve_ik"]
