# KUKA LWR4+, 7 DoF, from the standard DH parameters of learnOptimWBC's MdlLBR4p (Corke convention).
# The URDF is generated from wbopt/robots/urdf/lwr4p_dh.yaml by `python -m wbopt.robots.dh_urdf`.
# World frame = the URDF's root = lwr_link_0 (DH frame 0): base at the origin, z up; q = 0 is the
# arm stretched straight upward (flange lwr_ee = lwr_dh_7 at [0, 0, 1.178] m).
_target_: wbopt.robots.load_urdf_robot
name: lwr
urdf: urdf/lwr4p.urdf
distribution: wbopt
position_limits_deg: null   # [[lo, hi], ...] per joint, overrides the URDF
effort_limits: null         # N m per joint, overrides the URDF
velocity_limits_deg: null   # deg/s per joint
