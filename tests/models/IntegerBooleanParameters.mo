// Integer and Boolean parameters used in equations (and in an if-expression).
model IntegerBooleanParameters
  parameter Integer n = 3;
  parameter Boolean fast = true;
  parameter Boolean negative = false;
  Real x(start = 1, fixed = true);
  output Real y;
equation
  der(x) = (if fast then -n else -1)*x;
  y = if negative then -x else n*x;
end IntegerBooleanParameters;
