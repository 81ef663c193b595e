// Source: mtiller/ModelicaBook, ModelicaByExample/ArrayEquations/StateSpace/ABCD.mo and
//   Examples/LotkaVolterra.mo (read from the copy wilsonify/ModelicaByExample, mbe/c03ArrayEquations/StateSpace/)
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: the two classes gathered in one package. Equations unchanged (the A matrix depends on
//   the states; zero-size B, C, D, u, y).
package StateSpaceLotkaVolterra
  partial model ABCD "Equations written in (potentially non-linear) ABCD form"
    parameter Integer nx;
    parameter Integer ny;
    parameter Integer nu;
    parameter Real x0[nx]=fill(0,nx);
    Real A[nx,nx];
    Real B[nx,nu];
    Real C[ny,nx];
    Real D[ny,nu];
    Real u[nu];
    Real x[nx];
    Real y[ny];
  initial equation
    x = x0;
  equation
    der(x) = A*x+B*u;
    y = C*x+D*u;
  end ABCD;

  model LotkaVolterra "Lotka-Volterra model in state space form"
    parameter Real alpha=0.1 "Reproduction rate of prey";
    parameter Real beta=0.02 "Mortality rate of predator per prey";
    parameter Real gamma=0.4 "Mortality rate of predator";
    parameter Real delta=0.02 "Reproduction rate of predator per prey";
    parameter Real x_init=10 "Initial prey population";
    parameter Real y_init=10 "Initial predator population";
    extends ABCD(nx=2, nu=0, ny=0, x0={x_init, y_init});
  equation
    // This model is in ABCD form but the A matrix includes a
    // *nonlinear* term.
    A = [alpha-beta*x[2], 0; 0, -gamma+delta*x[1]];
    B = fill(0,2,0);
    C = fill(0,0,2);
    D = fill(0,0,0);
    u = fill(0,0);
  end LotkaVolterra;
end StateSpaceLotkaVolterra;
