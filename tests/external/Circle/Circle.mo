// Source: OpenModelica/OpenModelica, Examples/Circle.mo
// Licence: AGPL-3.0 or OSMC Public License 1.8 (OpenModelica's dual licence)
// Changes: none.
// Circle model

model Circle
  Real x_out;
  Real y_out;
  Real x(start=0.1);
  Real y(start=0.1);
equation
  der(x) = y;
  der(y) = x;
  x_out = x;
  y_out = y;
end Circle;
