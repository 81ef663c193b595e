// FMU interface: units and descriptions, parameters, a calculated parameter, an input and
// an output, literal and parameter-dependent starts, an initial equation, an assert, and
// the experiment annotation.
model Interface "interface test model"
  parameter Real L(unit = "m") = 2 "length";
  parameter Real k(unit = "1/s") = 0.5 "damping rate";
  parameter Real x0(unit = "m") = 0.1 "start position";
  parameter Real L2(unit = "m2") = L*L "length squared";
  input Real u(start = 0, unit = "m/s2") "acceleration";
  output Real y(unit = "m2") "position times length";
  Real x(start = x0, fixed = true, unit = "m") "position";
  Real v(start = 0.2, fixed = true, unit = "m/s") "velocity";
  Real w "decays from L2";
initial equation
  w = L2;
equation
  assert(L > 0, "length L must be positive");
  der(x) = v;
  der(v) = -k*v - x*x/L + u;
  der(w) = -k*w*x;
  y = L*x;
  annotation(experiment(StartTime = 0, StopTime = 3, Tolerance = 1e-7, Interval = 0.01));
end Interface;
