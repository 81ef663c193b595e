// Robertson's stiff chemical kinetics; y1 + y2 + y3 = 1 is conserved exactly.
model Robertson
  Real y1(start = 1, fixed = true);
  Real y2(start = 0, fixed = true);
  Real y3(start = 0, fixed = true);
  output Real total;
equation
  der(y1) = -0.04*y1 + 1e4*y2*y3;
  der(y2) = 0.04*y1 - 1e4*y2*y3 - 3e7*y2^2;
  der(y3) = 3e7*y2^2;
  total = y1 + y2 + y3;
end Robertson;
