// Derivatives in a coupled linear system: der(x) + der(y) = -x, der(x) - der(y) = -y.
model CoupledDerivatives
  Real x(start = 1, fixed = true);
  Real y(start = 0, fixed = true);
equation
  der(x) + der(y) = -x;
  der(x) - der(y) = -y;
end CoupledDerivatives;
