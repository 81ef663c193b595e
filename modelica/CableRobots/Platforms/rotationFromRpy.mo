within CableRobots.Platforms;
function rotationFromRpy "Rotation matrix R = Rz(yaw)*Ry(pitch)*Rx(roll) from roll, pitch, yaw in degrees"
  input Real rpy[3](each unit = "deg") "Roll, pitch, yaw";
  output Real R[3, 3](each unit = "1") "Rotation matrix, platform to world";
protected
  Real a[3](each unit = "rad") = rpy*3.141592653589793/180;
algorithm
  R := [cos(a[3]), -sin(a[3]), 0; sin(a[3]), cos(a[3]), 0; 0, 0, 1]
    *[cos(a[2]), 0, sin(a[2]); 0, 1, 0; -sin(a[2]), 0, cos(a[2])]
    *[1, 0, 0; 0, cos(a[1]), -sin(a[1]); 0, sin(a[1]), cos(a[1])];
  annotation(Documentation(info = "<html><p>The convention of <code>cablerobots.geometry</code>.</p></html>"),
    Icon(graphics = {
      Ellipse(extent = {{-100, 100}, {100, -100}}, lineColor = {108, 88, 49}, fillColor = {255, 215, 136}, fillPattern = FillPattern.Solid),
      Text(extent = {{-90, 60}, {90, -60}}, textString = "R(rpy)", textColor = {108, 88, 49}),
      Text(extent = {{-150, 150}, {150, 110}}, textString = "%name", textColor = {0, 0, 255})}));
end rotationFromRpy;
