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
  CableRobots.Interfaces.Frame frame_prev "Start of the previous segment (the bending spring at frame_a needs it)" annotation(Placement(transformation(origin = {-200, 80}, extent = {{-10, -10}, {10, 10}}), iconTransformation(origin = {-100, 70}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.Frame frame_a "Start of this element" annotation(Placement(transformation(origin = {-200, 0}, extent = {{-10, -10}, {10, 10}}), iconTransformation(origin = {-100, 0}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.Frame frame_b "The element's mass" annotation(Placement(transformation(origin = {200, 0}, extent = {{-10, -10}, {10, 10}}), iconTransformation(origin = {100, 0}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.Frame frame_aOut "frame_a passed on: the next element's frame_prev" annotation(Placement(transformation(origin = {200, 80}, extent = {{-10, -10}, {10, 10}}), iconTransformation(origin = {100, 70}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityInput vPrev "Velocity of frame_prev" annotation(Placement(transformation(origin = {-200, 40}, extent = {{-10, -10}, {10, 10}}), iconTransformation(origin = {-100, 40}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityInput va "Velocity of frame_a" annotation(Placement(transformation(origin = {-200, -50}, extent = {{-10, -10}, {10, 10}}), iconTransformation(origin = {-100, -40}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityOutput vb "Velocity of the mass" annotation(Placement(transformation(origin = {200, -50}, extent = {{-10, -10}, {10, 10}}), iconTransformation(origin = {100, -40}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.VelocityOutput vaOut "Velocity of frame_a passed on" annotation(Placement(transformation(origin = {200, 40}, extent = {{-10, -10}, {10, 10}}), iconTransformation(origin = {100, 40}, extent = {{-10, -10}, {10, 10}})));
  CableRobots.Interfaces.RealInput deltaL(unit = "m") "Change of the unstretched length (the paper's prismaticCable/moveCable)" annotation(Placement(transformation(origin = {-40, 120}, extent = {{-10, -10}, {10, 10}}, rotation = 270), iconTransformation(origin = {-50, 100}, extent = {{-10, -10}, {10, 10}}, rotation = 270)));
  CableRobots.Interfaces.RealInput deltaLRate(unit = "m/s") "Rate of deltaL" annotation(Placement(transformation(origin = {20, 120}, extent = {{-10, -10}, {10, 10}}, rotation = 270), iconTransformation(origin = {10, 100}, extent = {{-10, -10}, {10, 10}}, rotation = 270)));
  CableRobots.Interfaces.RealInput mElm(unit = "kg") "Mass of the element" annotation(Placement(transformation(origin = {110, 120}, extent = {{-10, -10}, {10, 10}}, rotation = 270), iconTransformation(origin = {60, 100}, extent = {{-10, -10}, {10, 10}}, rotation = 270)));
  CableRobots.Interfaces.RealInput cElm(unit = "N/m") "Axial stiffness of the element" annotation(Placement(transformation(origin = {-70, 120}, extent = {{-10, -10}, {10, 10}}, rotation = 270), iconTransformation(origin = {-80, 100}, extent = {{-10, -10}, {10, 10}}, rotation = 270)));
  CableRobots.Interfaces.RealInput dElm(unit = "N.s/m") "Axial damping of the element" annotation(Placement(transformation(origin = {-10, 120}, extent = {{-10, -10}, {10, 10}}, rotation = 270), iconTransformation(origin = {-20, 100}, extent = {{-10, -10}, {10, 10}}, rotation = 270)));
  CableRobots.Components.AxialSpringDamper spring(tensionDependentDamping = tensionDependentDamping, T_ref = T_ref) "The paper's prismatic_x with springDamperParallel" annotation(Placement(transformation(origin = {-20, 0}, extent = {{-30, -30}, {30, 30}})));
  CableRobots.Components.BendingSpringDamper bending(cRot = cRot, dRot = dRot) "The paper's revolute joints with springdamperRot_y/z" annotation(Placement(transformation(origin = {-120, 50}, extent = {{-30, -30}, {30, 30}})));
  CableRobots.Components.PointMass mass(r_start = r_start, g = g, dDrag = dDrag) "The paper's body m" annotation(Placement(transformation(origin = {100, -50}, extent = {{-20, -20}, {20, 20}})));
equation
  spring.lRest = lElm0 + deltaL;
  spring.lRestRate = deltaLRate;
  spring.c = cElm;
  spring.d = dElm;
  mass.m = mElm;
  connect(frame_a, spring.frame_a) annotation(Line(points = {{-200, 0}, {-50, 0}}, color = {95, 95, 95}, thickness = 0.5));
  connect(spring.frame_b, mass.frame) annotation(Line(points = {{10, 0}, {60, 0}, {60, -50}, {80, -50}}, color = {95, 95, 95}, thickness = 0.5));
  connect(mass.frame, frame_b) annotation(Line(points = {{80, -50}, {60, -50}, {60, 0}, {200, 0}}, color = {95, 95, 95}, thickness = 0.5));
  connect(frame_prev, bending.frame_p) annotation(Line(points = {{-200, 80}, {-165, 80}, {-165, 50}, {-150, 50}}, color = {95, 95, 95}, thickness = 0.5));
  connect(frame_a, bending.frame_a) annotation(Line(points = {{-200, 0}, {-120, 0}, {-120, 20}}, color = {95, 95, 95}, thickness = 0.5));
  connect(mass.frame, bending.frame_b) annotation(Line(points = {{80, -50}, {60, -50}, {60, 50}, {-90, 50}}, color = {95, 95, 95}, thickness = 0.5));
  connect(va, spring.va) annotation(Line(points = {{-200, -50}, {-70, -50}, {-70, -18}, {-50, -18}}, color = {0, 127, 0}));
  connect(mass.v, spring.vb) annotation(Line(points = {{120, -50}, {140, -50}, {140, -90}, {-2, -90}, {-2, -30}}, color = {0, 127, 0}));
  connect(vPrev, bending.vp) annotation(Line(points = {{-200, 40}, {-175, 40}, {-175, 32}, {-150, 32}}, color = {0, 127, 0}));
  connect(va, bending.va) annotation(Line(points = {{-200, -50}, {-135, -50}, {-135, 20}}, color = {0, 127, 0}));
  connect(mass.v, bending.vb) annotation(Line(points = {{120, -50}, {140, -50}, {140, 95}, {-102, 95}, {-102, 80}}, color = {0, 127, 0}));
  connect(mass.v, vb) annotation(Line(points = {{120, -50}, {200, -50}}, color = {0, 127, 0}));
  connect(frame_a, frame_aOut) annotation(Line(points = {{-200, 0}, {-185, 0}, {-185, 105}, {185, 105}, {185, 80}, {200, 80}}, color = {95, 95, 95}, thickness = 0.5));
  vaOut.v = va.v;
  annotation(
    Diagram(coordinateSystem(extent = {{-200, -120}, {200, 120}}), graphics = {
      Text(extent = {{-195, -98}, {195, -106}}, textString = "bending: the paper's revolute joints with springdamperRot;  spring: prismatic_x with springDamperParallel and prismaticCable;  mass: body m", textColor = {64, 64, 64}),
      Text(extent = {{-195, -108}, {195, -116}}, textString = "equations: spring.lRest = lElm0 + deltaL, spring.lRestRate = deltaLRate, spring.c = cElm, spring.d = dElm, mass.m = mElm, vaOut.v = va.v", textColor = {0, 0, 127})}),Icon(graphics = {
      Line(points = {{-100, 0}, {-72, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Ellipse(extent = {{-72, 12}, {-48, -12}}, lineColor = {0, 0, 0}, fillColor = {255, 255, 255}, fillPattern = FillPattern.Solid),
      Ellipse(extent = {{-84, 24}, {-36, -24}}, lineColor = {0, 0, 0}, startAngle = 30, endAngle = 150, closure = EllipseClosure.None),
      Line(points = {{-48, 0}, {-35, 0}, {-27, 20}, {-11, -20}, {5, 20}, {21, -20}, {29, 0}, {38, 0}}, color = {0, 0, 0}),
      Ellipse(extent = {{38, 22}, {82, -22}}, lineColor = {0, 0, 0}, fillColor = {95, 95, 95}, fillPattern = FillPattern.Sphere),
      Line(points = {{82, 0}, {100, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Line(points = {{-90, 70}, {90, 70}}, color = {95, 95, 95}, pattern = LinePattern.Dot),
      Line(points = {{-90, 40}, {90, 40}}, color = {0, 127, 0}, pattern = LinePattern.Dot),
      Text(extent = {{-100, -50}, {100, -80}}, textString = "lElm0=%lElm0", textColor = {0, 0, 0}),
      Text(extent = {{-150, -105}, {150, -140}}, textString = "%name", textColor = {0, 0, 255})}),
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
is not modelled.</p>
<p><img src=\"modelica://CableRobots/Resources/Images/Figure2_ElementaryCable.png\" alt=\"Diagram of ElementaryCable (the paper's Figure 2)\"/></p></html>"));
end ElementaryCable;
