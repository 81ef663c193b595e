// Literal start value on a state with fixed = true: x = x(0) exp(-k t).
model StartLiteral "decay from a literal start value"
  parameter Real k(unit = "1/s") = 1.5 "decay rate";
  Real x(start = 2.0, fixed = true, unit = "m") "position";
equation
  der(x) = -k*x;
  annotation(experiment(StartTime = 0, StopTime = 2, Tolerance = 1e-7, Interval = 0.01));
end StartLiteral;
