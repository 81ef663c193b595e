"""The CABLAR robot in plain numpy: geometry (Tables 1-2), inverse kinematics, tension
distribution, trajectories (Table 4) and winch feed-forward. Nothing here knows of FMUs."""
