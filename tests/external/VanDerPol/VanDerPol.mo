// Source: OpenModelica/OpenModelica, Examples/VanDerPol.mo
// Licence: AGPL-3.0 or OSMC Public License 1.8 (OpenModelica's dual licence)
// Changes: none.
// Van der Pol model

model VanDerPol	"Van der Pol oscillator model"
  Real x(start = 1);
  Real y(start = 1);
  parameter Real lambda = 0.3;
equation
  der(x) = y;
  der(y) = - x + lambda*(1 - x*x)*y;
end VanDerPol;
