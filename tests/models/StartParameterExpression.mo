// Start value given by a parameter expression; b is a calculatedParameter.
model StartParameterExpression
  parameter Real a = 2 "rate";
  parameter Real b = 3*a + 1 "start, computed from a";
  Real x(start = b, fixed = true);
  output Real y;
equation
  der(x) = -a*x;
  y = b - x;
end StartParameterExpression;
