within CableRobots.Cables;
model ElementaryCable "Step 1: one cable element: lumped mass, pull-only axial spring-damper, bending spring-damper, length change"
  import CableRobots.Types;
  parameter Types.Length lElm0 = 1 "Unstretched length of the element's spring at deltaL = 0";
  parameter Types.RotationalSpringConstant cRot = 100 "Bending spring constant at frame_a";
  parameter Types.RotationalDampingConstant dRot = 0.1 "Bending damping constant at frame_a";
  parameter Boolean tensionDependentDamping = false "Axial damping falls with tension";
  parameter Types.Force T_ref = 10 "Tension scale of the tension-dependent damping";
  parameter Types.Position r_start[3] = {lElm0, 0, 0} "Initial position of the mass" annotation(Dialog(group = "Initialization"));
  parameter Types.Acceleration g[3] = {0, 0, -9.81} "Gravity (world frame)";
  parameter Types.TranslationalDampingConstant dDrag = 0 "Linear drag on the mass";
  CableRobots.Interfaces.Frame frame_prev "Start of the previous segment (the bending spring at frame_a needs it)";
  CableRobots.Interfaces.Frame frame_a "Start of this element";
  CableRobots.Interfaces.Frame frame_b "The element's mass";
  CableRobots.Interfaces.Frame frame_aOut "frame_a passed on: the next element's frame_prev";
  CableRobots.Interfaces.VelocityInput vPrev "Velocity of frame_prev";
  CableRobots.Interfaces.VelocityInput va "Velocity of frame_a";
  CableRobots.Interfaces.VelocityOutput vb "Velocity of the mass";
  CableRobots.Interfaces.VelocityOutput vaOut "Velocity of frame_a passed on";
  CableRobots.Interfaces.RealInput deltaL(unit = "m") "Change of the unstretched length (the paper's prismaticCable/moveCable)";
  CableRobots.Interfaces.RealInput deltaLRate(unit = "m/s") "Rate of deltaL";
  CableRobots.Interfaces.RealInput mElm(unit = "kg") "Mass of the element";
  CableRobots.Interfaces.RealInput cElm(unit = "N/m") "Axial stiffness of the element";
  CableRobots.Interfaces.RealInput dElm(unit = "N.s/m") "Axial damping of the element";
  CableRobots.Components.AxialSpringDamper spring(tensionDependentDamping = tensionDependentDamping, T_ref = T_ref) "The paper's prismatic_x with springDamperParallel";
  CableRobots.Components.BendingSpringDamper bending(cRot = cRot, dRot = dRot) "The paper's revolute joints with springdamperRot_y/z";
  CableRobots.Components.PointMass mass(r_start = r_start, g = g, dDrag = dDrag) "The paper's body m";
equation
  spring.lRest = lElm0 + deltaL;
  spring.lRestRate = deltaLRate;
  spring.c = cElm;
  spring.d = dElm;
  mass.m = mElm;
  connect(frame_a, spring.frame_a);
  connect(spring.frame_b, mass.frame);
  connect(mass.frame, frame_b);
  connect(frame_prev, bending.frame_p);
  connect(frame_a, bending.frame_a);
  connect(mass.frame, bending.frame_b);
  connect(va, spring.va);
  connect(mass.v, spring.vb);
  connect(vPrev, bending.vp);
  connect(va, bending.va);
  connect(mass.v, bending.vb);
  connect(mass.v, vb);
  connect(frame_a, frame_aOut);
  vaOut.v = va.v;
  annotation(Icon(graphics = {Line(points = {{-100, 0}, {-40, 0}, {-30, 20}, {-10, -20}, {10, 20}, {20, 0}, {40, 0}}),
    Ellipse(extent = {{40, 20}, {80, -20}}, fillPattern = FillPattern.Solid), Line(points = {{80, 0}, {100, 0}})}),
    Documentation(info = "<html>
<p>Step 1 of the paper (its Figure 2), as point-mass mechanics. From frame_a to frame_b:</p>
<ul>
<li>a bending spring-damper at frame_a (<a href=\"modelica://CableRobots.Components.BendingSpringDamper\">BendingSpringDamper</a>)
between the previous segment (frame_prev&rarr;frame_a) and this element's segment: the paper's
revolute joints with rotational spring-dampers in both transverse directions (cRot, dRot);</li>
<li>a pull-only axial spring-damper (<a href=\"modelica://CableRobots.Components.AxialSpringDamper\">AxialSpringDamper</a>),
the paper's prismatic_x with springDamperParallel, whose stiffness and damping are inputs;</li>
<li>the length change <code>deltaL</code> moves the rest length (lElm0 + deltaL): the paper's
prismaticCable driven by moveCable;</li>
<li>the lumped mass (<a href=\"modelica://CableRobots.Components.PointMass\">PointMass</a>), the paper's
body m, whose mass is an input.</li>
</ul>
<p>A rotation about the cable's own axis (the paper's revolute_x) has no meaning for point masses and
is not modelled.</p></html>"));
end ElementaryCable;
