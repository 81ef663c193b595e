within CableRobots.Examples;
model CABLARHold "CABLAR holding its start pose (Table 4, P1) under the static tension distribution"
  import CableRobots.Types;
  parameter Types.Force T0[8] = {27.738, 28.515, 68.964, 68.935, 6.0, 6.0, 60.931, 61.241}
    "Static cable tensions at P1: a QP with a 6 N floor (cablerobots.tension.solve_tensions)";
  CableRobots.Robots.CABLAR robot(T0 = T0) "The robot, starting at P1 in the pulley plane";
  output Types.Position r[3] "Platform position";
  output Types.AngleDeg rpy[3] "Platform roll, pitch, yaw";
  output Types.Force T[8] "Cable tensions at the platform";
equation
  robot.lCmd = robot.lHold; // the unstretched lengths that carry T0 over the start geometry
  robot.lCmdRate = zeros(8);
  r = robot.r;
  rpy = robot.rpy;
  T = robot.T;
  annotation(experiment(StopTime = 2, Tolerance = 1e-6, Interval = 0.01),
    Documentation(info = "<html><p>The winches hold the unstretched lengths that carry the static tension
distribution T0 at the start pose (computed in Python by <code>cablerobots.tension</code> with a 6 N floor, the
platform weight and no inertia). The cables start straight, so the platform only settles by the small sag of
the cables and rings down. The trajectory of Table 4 is driven from Python (<code>cablerobots cablar</code>),
which commands <code>Robots.CABLAR</code>'s inputs lCmd with feed-forward winch commands.</p></html>"));
end CABLARHold;
