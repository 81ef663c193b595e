// Outputs that depend on parameters and calculated parameters only.
model ParameterDependentOutputs
  parameter Real k = 2;
  parameter Real c = k^2 + 1;
  output Real y "k t + c";
  output Real z "constant c";
equation
  y = k*time + c;
  z = c;
end ParameterDependentOutputs;
