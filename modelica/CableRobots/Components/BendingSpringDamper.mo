within CableRobots.Components;
model BendingSpringDamper "Bending spring-damper at a joint between two neighbouring segments (both transverse directions)"
  import CableRobots.Types;
  parameter Types.RotationalSpringConstant cRot = 100 "Rotational spring constant";
  parameter Types.RotationalDampingConstant dRot = 0.1 "Rotational damping constant";
  parameter Types.Length lEps = 1e-9 "Regularises directions at zero length";
  CableRobots.Interfaces.Frame frame_p "Start of the previous segment" annotation(Placement(transformation(origin = {-100, 0}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.Frame frame_a "The joint" annotation(Placement(transformation(origin = {0, -100}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.Frame frame_b "End of the next segment" annotation(Placement(transformation(origin = {100, 0}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityInput vp "Velocity of frame_p" annotation(Placement(transformation(origin = {-100, -60}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityInput va "Velocity of frame_a" annotation(Placement(transformation(origin = {-50, -100}, extent = {{-10, -10}, {10, 10}}, rotation = 90)));
  CableRobots.Interfaces.VelocityInput vb "Velocity of frame_b" annotation(Placement(transformation(origin = {60, 100}, extent = {{-10, -10}, {10, 10}}, rotation = 270)));
  Real cosAngle(unit = "1") "Cosine of the bending angle";
protected
  Types.Length l1 = sqrt((frame_a.r - frame_p.r)*(frame_a.r - frame_p.r) + lEps^2);
  Types.Length l2 = sqrt((frame_b.r - frame_a.r)*(frame_b.r - frame_a.r) + lEps^2);
  Real e1[3](each unit = "1") = (frame_a.r - frame_p.r)/l1 "Direction of the previous segment";
  Real e2[3](each unit = "1") = (frame_b.r - frame_a.r)/l2 "Direction of the next segment";
  Real e1dot[3](each unit = "1/s") = ((va.v - vp.v) - e1*(e1*(va.v - vp.v)))/l1;
  Real e2dot[3](each unit = "1/s") = ((vb.v - va.v) - e2*(e2*(vb.v - va.v)))/l2;
  Real w[3](each unit = "1/s") = e2dot - e1dot "Rate of the bending vector e2 - e1";
  // Gradients of the energy cRot*(1 - e1.e2) and of the Rayleigh function dRot/2*|w|^2
  // with respect to the two segment vectors; the node forces follow from them.
  Types.Force g1[3] = -cRot*(e2 - e1*(e1*e2))/l1 - dRot*(w - e1*(e1*w))/l1;
  Types.Force g2[3] = -cRot*(e1 - e2*(e2*e1))/l2 + dRot*(w - e2*(e2*w))/l2;
equation
  cosAngle = e1*e2;
  frame_p.f = -g1;
  frame_a.f = -(g2 - g1);
  frame_b.f = g2;
  annotation(Icon(graphics = {
      Line(points = {{-100, 0}, {-70, 0}, {-15, 14}}, color = {0, 0, 0}, thickness = 0.5),
      Line(points = {{15, 14}, {70, 0}, {100, 0}}, color = {0, 0, 0}, thickness = 0.5),
      Line(points = {{0, 0}, {0, -90}}, color = {0, 0, 0}),
      Ellipse(extent = {{-50, 70}, {50, -30}}, lineColor = {0, 0, 0}, startAngle = 20, endAngle = 160, closure = EllipseClosure.None),
      Ellipse(extent = {{-35, 55}, {35, -15}}, lineColor = {0, 0, 0}, startAngle = 20, endAngle = 160, closure = EllipseClosure.None),
      Ellipse(extent = {{-16, 36}, {16, 4}}, lineColor = {0, 0, 0}, fillColor = {255, 255, 255}, fillPattern = FillPattern.Solid),
      Text(extent = {{-150, 125}, {40, 85}}, textString = "%name", textColor = {0, 0, 255})}),
    Documentation(info = "<html>
<p>The point-mass counterpart of the paper's revolute joints with rotational spring-dampers about
both transverse axes. With unit directions e1 (previous segment, p&rarr;a) and e2 (next segment,
a&rarr;b) the bending energy is</p>
<pre>  E = cRot &middot; (1 - e1&middot;e2) = cRot &middot; (1 - cos &theta;)  &asymp; cRot &middot; &theta;&sup2;/2</pre>
<p>so the moment is cRot&middot;sin &theta; (cRot&middot;&theta; for small angles, as a linear rotational
spring), and the damping is the Rayleigh function R = dRot/2 &middot; |d(e2 - e1)/dt|&sup2;, which acts on
the bending rate in both transverse directions. The node forces are minus the gradients; they sum to
zero and carry no net moment about the joint beyond the bending couple. The form is smooth everywhere,
including the straight configuration (no atan2 or acos of a vanishing cross product).</p>
</html>"));
end BendingSpringDamper;
