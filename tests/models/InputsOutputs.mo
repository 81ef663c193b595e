// Top-level inputs and outputs: an integrator driven by u, an output mixing u and x.
model InputsOutputs
  input Real u(start = 0) "drive";
  input Real w(start = 1);
  output Real y "2 u + x";
  output Real z;
  Real x(start = 0, fixed = true);
equation
  der(x) = u;
  y = 2*u + x;
  z = w*x;
end InputsOutputs;
