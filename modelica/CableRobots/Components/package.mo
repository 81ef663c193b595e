within CableRobots;
package Components "Mechanical elements of the point-mass cable model"
  annotation(Documentation(info = "<html><p>Point masses, pull-only axial spring-dampers, bending
spring-dampers between neighbouring segments, fixed points and the sag test's slider.</p></html>"));
end Components;
