within CableRobots.Platforms;
function rotationFromRpy "Rotation matrix R = Rz(yaw)*Ry(pitch)*Rx(roll) from roll, pitch, yaw in degrees"
  input Real rpy[3](each unit = "deg") "Roll, pitch, yaw";
  output Real R[3, 3] "Rotation matrix, platform to world";
protected
  Real a[3] = rpy*3.141592653589793/180;
algorithm
  R := [cos(a[3]), -sin(a[3]), 0; sin(a[3]), cos(a[3]), 0; 0, 0, 1]
    *[cos(a[2]), 0, sin(a[2]); 0, 1, 0; -sin(a[2]), 0, cos(a[2])]
    *[1, 0, 0; 0, cos(a[1]), -sin(a[1]); 0, sin(a[1]), cos(a[1])];
  annotation(Documentation(info = "<html><p>The convention of <code>cablerobots.geometry</code>.</p></html>"));
end rotationFromRpy;
