within CableRobots.Examples;
model PayOut "A winch pays out cable under a hanging load: length, mass and stiffness change with the input"
  import CableRobots.Types;
  parameter Types.Length L = 1 "Initial cable length";
  parameter Types.Mass mLoad = 1 "Load";
  parameter Integer nElm = 5 "No. of cable elements";
  parameter Integer stiffnessRule = 1 "1 = paper eq. (8), 2 = series-consistent";
  parameter Types.TranslationalDampingConstant dAxial = 10 "Axial damping constant (Table 3)";
  parameter Types.LinearDensity mSpec = 0.012 "Specific mass of the cable";
  input Types.Length deltaCable(start = 0) "Cable paid out by the winch";
  input Types.Velocity deltaCableRate(start = 0) "Winch speed: the rate of deltaCable";
  CableRobots.Components.Fixed top(r = {0, 0, L}) "Pulley";
  CableRobots.Cables.ExtensibleCable cable(nElm = nElm, l0 = L, mSpec = mSpec, dAxial = dAxial,
    bB = {0, 0, L}, rB_0 = {0, 0, 0}, pP = {0, 0, 0}, stiffnessRule = stiffnessRule) "The cable";
  CableRobots.Components.Load load(m = mLoad, r_start = {0, 0, 0}) "The load";
  output Types.Length l "Cable length";
  output Types.TranslationalSpringConstant k "Cable stiffness E*A/l";
  output Types.Mass m "Cable mass";
  output Types.Force tension "Tension at the load";
  output Types.Position zLoad "Height of the load";
equation
  cable.deltaCable = deltaCable;
  cable.deltaCableRate = deltaCableRate;
  l = cable.l;
  k = cable.k;
  m = cable.m;
  tension = cable.T;
  zLoad = load.frame.r[3];
  connect(top.frame, cable.frame_a);
  connect(top.v, cable.va);
  connect(cable.frame_b, load.frame);
  connect(load.v, cable.vb);
  annotation(experiment(StopTime = 2, Tolerance = 1e-7, Interval = 0.001),
    Documentation(info = "<html><p>The winch input <code>deltaCable</code> lengthens the cable: every
spring's rest length grows by deltaCable/(nElm+1), the stiffness follows eq. (7) and the mass eqs.
(10)/(11), so k&middot;l = E&middot;A and m/l = mSpec stay constant (the paper's Figure 9).</p></html>"));
end PayOut;
