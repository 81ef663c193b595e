// Damped harmonic oscillator, second order written as two first-order equations.
model Oscillator
  parameter Real m = 1;
  parameter Real d = 0.4;
  parameter Real c = 4;
  Real s(start = 1, fixed = true, unit = "m");
  Real v(start = 0, fixed = true, unit = "m/s");
  output Real a(unit = "m/s2");
equation
  der(s) = v;
  m*der(v) = -d*v - c*s;
  a = der(v);
end Oscillator;
