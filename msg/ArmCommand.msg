# 7 values in [-1, 1]: delta eef position (x0.05 m), delta orientation axis-angle (x0.5 rad), gripper (-1 open, +1 close)
Header header
float64[] action
