// Parameter array binding and sqrt(a*a) (a dot product) in a parameter binding.
model ParameterArrayBinding
  parameter Real a[3] = {1, 2, 2};
  parameter Real n = sqrt(a*a) "norm of a";
  parameter Real c[3] = a/n "unit vector";
  Real x(start = 1, fixed = true);
  output Real y;
equation
  der(x) = -n*x;
  y = c[2]*x;
end ParameterArrayBinding;
