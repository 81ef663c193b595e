// Source: mtiller/ModelicaBook, ModelicaByExample/BasicEquations/LotkaVolterra/ClassicModel.mo,
//   QuiescentModelWithInheritance.mo and QuiescentModelWithModifications.mo
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: the three classes gathered in one package (no `within`). Equations unchanged.
package LotkaVolterraQuiescent
  model ClassicModel "This is the typical equation-oriented model"
    parameter Real alpha=0.1 "Reproduction rate of prey";
    parameter Real beta=0.02 "Mortality rate of predator per prey";
    parameter Real gamma=0.4 "Mortality rate of predator";
    parameter Real delta=0.02 "Reproduction rate of predator per prey";
    parameter Real x0=10 "Start value of prey population";
    parameter Real y0=10 "Start value of predator population";
    Real x(start=x0) "Prey population";
    Real y(start=y0) "Predator population";
  equation
    der(x) = x*(alpha-beta*y);
    der(y) = y*(delta*x-gamma);
  end ClassicModel;

  model QuiescentModelWithInheritance "Steady state model with inheritance"
    extends ClassicModel;
  initial equation
    der(x) = 0;
    der(y) = 0;
  end QuiescentModelWithInheritance;

  model QuiescentModelWithModifications "Steady state model with modifications"
    extends QuiescentModelWithInheritance(gamma=0.3, delta=0.01);
  end QuiescentModelWithModifications;
end LotkaVolterraQuiescent;
