within CableRobots.Cables;
model IntermediateCable "Step 2: a chain of nElm elementary cables plus the extra spring-damper"
  import CableRobots.Types;
  parameter Integer nElm(min = 1) = 5 "Number of cable elements (masses)";
  parameter Types.Length lRest0 = 1 "Unstretched length of each of the nElm+1 springs at deltaCable = 0";
  parameter Types.Position rA0[3] = {0, 0, 0} "Initial position of frame_a" annotation(Dialog(group = "Initialization"));
  parameter Types.Position rB0[3] = {(nElm + 1)*lRest0, 0, 0} "Initial position of frame_b; the chain starts straight" annotation(Dialog(group = "Initialization"));
  parameter Types.RotationalSpringConstant cRot = 100 "Bending spring constant between segments";
  parameter Types.RotationalDampingConstant dRot = 0.1 "Bending damping constant between segments";
  parameter Boolean clampA = false "The first segment bends against the world direction rB0 - rA0 (a clamp); else it leaves frame_a freely";
  parameter Boolean tensionDependentDamping = false "Axial damping falls with tension";
  parameter Types.Force T_ref = 10 "Tension scale of the tension-dependent damping";
  parameter Types.Acceleration g[3] = {0, 0, -9.81} "Gravity (world frame)";
  parameter Types.TranslationalDampingConstant dDrag = 0 "Linear drag on every mass";
  CableRobots.Interfaces.Frame frame_a "Cable start (e.g. the pulley)";
  CableRobots.Interfaces.Frame frame_b "Cable end (e.g. the platform)";
  CableRobots.Interfaces.VelocityInput va "Velocity of frame_a";
  CableRobots.Interfaces.VelocityInput vb "Velocity of frame_b";
  CableRobots.Interfaces.RealInput deltaCable(unit = "m") "Change of the whole cable's unstretched length";
  CableRobots.Interfaces.RealInput deltaCableRate(unit = "m/s") "Rate of deltaCable (the winch speed)";
  CableRobots.Interfaces.RealInput mElm(unit = "kg") "Mass of each element";
  CableRobots.Interfaces.RealInput cstiff(unit = "N/m") "Stiffness of each of the nElm+1 springs";
  CableRobots.Interfaces.RealInput dAxial(unit = "N.s/m") "Axial damping of each spring";
  CableRobots.Interfaces.RealOutput T(unit = "N") "Tension at frame_b (of the extra spring)";
  ElementaryCable elm[nElm](
    each lElm0 = lRest0,
    cRot = {if i == 1 and not clampA then 0 else cRot for i in 1:nElm},
    dRot = {if i == 1 and not clampA then 0 else dRot for i in 1:nElm},
    r_start = {rA0 + i/(nElm + 1)*(rB0 - rA0) for i in 1:nElm},
    each tensionDependentDamping = tensionDependentDamping,
    each T_ref = T_ref,
    each g = g,
    each dDrag = dDrag) "The chain of elements";
  CableRobots.Components.AxialSpringDamper springDamperParallel(
    tensionDependentDamping = tensionDependentDamping, T_ref = T_ref) "The extra spring-damper to frame_b (the '+1' of eq. 8)";
  CableRobots.Components.ClampReference clamp(direction = rB0 - rA0, lever = lRest0) "Reference direction of the first bending spring";
equation
  for i in 1:nElm loop
    elm[i].deltaL = deltaCable/(nElm + 1);
    elm[i].deltaLRate = deltaCableRate/(nElm + 1);
    elm[i].mElm = mElm;
    elm[i].cElm = cstiff;
    elm[i].dElm = dAxial;
  end for;
  springDamperParallel.lRest = lRest0 + deltaCable/(nElm + 1);
  springDamperParallel.lRestRate = deltaCableRate/(nElm + 1);
  springDamperParallel.c = cstiff;
  springDamperParallel.d = dAxial;
  T = springDamperParallel.T;
  // frame_a, and the clamp's virtual point behind it for the first bending spring
  connect(frame_a, elm[1].frame_a);
  connect(va, elm[1].va);
  connect(frame_a, clamp.frame_a);
  connect(va, clamp.va);
  connect(clamp.frame_p, elm[1].frame_prev);
  connect(clamp.vp, elm[1].vPrev);
  // the chain: element i starts at mass i-1; its bending spring also needs the point before,
  // which is where element i-1 starts
  for i in 2:nElm loop
    connect(elm[i - 1].frame_b, elm[i].frame_a);
    connect(elm[i - 1].vb, elm[i].va);
    connect(elm[i - 1].frame_aOut, elm[i].frame_prev);
    connect(elm[i - 1].vaOut, elm[i].vPrev);
  end for;
  // the extra spring from the last mass to frame_b (no bending spring: the platform end is a pin)
  connect(elm[nElm].frame_b, springDamperParallel.frame_a);
  connect(elm[nElm].vb, springDamperParallel.va);
  connect(springDamperParallel.frame_b, frame_b);
  connect(vb, springDamperParallel.vb);
  annotation(Icon(graphics = {Line(points = {{-100, 0}, {100, 0}}, thickness = 1),
    Ellipse(extent = {{-60, 10}, {-40, -10}}, fillPattern = FillPattern.Solid),
    Ellipse(extent = {{-10, 10}, {10, -10}}, fillPattern = FillPattern.Solid),
    Ellipse(extent = {{40, 10}, {60, -10}}, fillPattern = FillPattern.Solid)}),
    Documentation(info = "<html>
<p>Step 2 of the paper (its Figure 3): nElm <a href=\"modelica://CableRobots.Cables.ElementaryCable\">elementary
cables</a> in a chain, followed by the extra spring-damper (the paper's three-dimensional springDamperParallel)
to frame_b, so the cable has nElm masses and nElm+1 springs. The inputs <code>deltaCable</code>,
<code>mElm</code> and <code>cstiff</code> are the paper's deltaCable, mElm and cstiff: every spring's rest
length grows by deltaCable/(nElm+1).</p>
<p>The paper initialises the element mass and stiffness through unitDelay blocks (eqs. (7) and (9) without
&Delta;l). Here mass and stiffness are continuous functions of the current length from the start, so no
delay is needed: at t = 0 they equal the paper's initial values.</p>
<p>Bending: a spring-damper at every mass between its two segments, and at frame_a either against the
world direction rB0 - rA0 (<code>clampA = true</code>, e.g. a clamped end) or none (a free pulley exit).
The platform end frame_b is a pin.</p></html>"));
end IntermediateCable;
