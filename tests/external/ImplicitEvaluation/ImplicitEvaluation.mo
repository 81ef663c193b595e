// Source: mtiller/ModelicaBook, ModelicaByExample/Functions/Nonlinearities/ImplicitEvaluation.mo
//   and Quadratic.mo (read from the copy wilsonify/ModelicaByExample, mbe/c04Functions/Nonlinearities/)
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: model and function gathered in one package; the inverse() annotation of Quadratic
//   removed (it names InverseQuadratic, not needed here). Equations unchanged.
package ImplicitEvaluation
  function Quadratic "A quadratic function"
    input Real a "2nd order coefficient";
    input Real b "1st order coefficient";
    input Real c "constant term";
    input Real x "independent variable";
    output Real y "dependent variable";
  algorithm
    y := a*x*x + b*x + c;
  end Quadratic;

  model ImplicitEvaluation
    "Model that requires the inverse of the quadratic function"
    parameter Real y_guess=2;
    Real y(start=y_guess);
  equation
    time+1 = Quadratic(2.0, 3.0, 1.0, y);
  end ImplicitEvaluation;
end ImplicitEvaluation;
