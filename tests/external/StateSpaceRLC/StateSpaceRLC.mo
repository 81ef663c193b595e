// Source: mtiller/ModelicaBook, ModelicaByExample/ArrayEquations/StateSpace/LTI.mo and Examples/RLC.mo
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: the two classes gathered in one package. Equations unchanged.
package StateSpaceRLC
  model LTI
    "Equations written in ABCD form where matrices are also time-invariant"
    parameter Integer nx=0 "Number of states";
    parameter Integer nu=0 "Number of inputs";
    parameter Integer ny=0 "Number of outputs";
    parameter Real A[nx,nx]=fill(0,nx,nx);
    parameter Real B[nx,nu]=fill(0,nx,nu);
    parameter Real C[ny,nx]=fill(0,ny,nx);
    parameter Real D[ny,nu]=fill(0,ny,nu);
    parameter Real x0[nx]=fill(0,nx) "Initial conditions";
    Real x[nx] "State vector";
    Real u[nu] "Input vector";
    Real y[ny] "Output vector";
  initial equation
    x = x0 "Specify initial conditions";
  equation
    der(x) = A*x+B*u;
    y = C*x+D*u;
  end LTI;

  model RLC "State space version of an RLC circuit"
    parameter Real Vb=24;
    parameter Real L=1;
    parameter Real R=100;
    parameter Real C=1e-3;
    LTI abcd(nx=2, nu=1, ny=2, x0={0,0},
             A=[-1/(R*C), 1/C; -1/L, 0],
             B=[0; 1/L],
             C=[1/R, 0; -1/R, 1],
             D=[0; 0]);
  equation
    /*
    der(V) = i_L/C-V/(R*C);
    der(i_L) = (Vb-V)/L;
    i_R = V/R;
    i_C = i_L-V/R;
    */
    abcd.u = {Vb};
  end RLC;
end StateSpaceRLC;
