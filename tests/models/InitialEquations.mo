// initial equation section fixing states from parameters and from each other.
model InitialEquations
  parameter Real p = 1.5;
  Real x;
  Real y;
initial equation
  x = 2*p;
  y = x + 1;
equation
  der(x) = -x;
  der(y) = -2*y;
end InitialEquations;
