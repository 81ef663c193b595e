// Source: mtiller/ModelicaBook, ModelicaByExample/ArrayEquations/StateSpace/LTI.mo and
//   Examples/RotationalSMD.mo (read from the copy wilsonify/ModelicaByExample, mbe/c03ArrayEquations/StateSpace/)
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: the two classes gathered in one package. Equations unchanged (zero-size u and y).
package StateSpaceSMD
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

  model RotationalSMD
    "State space version of a rotational spring-mass-damper system"
    parameter Real J1=0.4;
    parameter Real J2=1.0;
    parameter Real c1=11;
    parameter Real c2=5;
    parameter Real d1=0.2;
    parameter Real d2=1.0;
    extends LTI(nx=4, nu=0, ny=0, x0={0, 1, 0, 0},
                    A=[0, 0, 1, 0;
                       0, 0, 0, 1;
                       -c1/J1, c1/J1, -d1/J1, d1/J1;
                       c1/J2, -c1/J2-c2/J2, d1/J2, -d1/J2-d2/J2]);
  equation
    u = fill(0, 0);
  end RotationalSMD;
end StateSpaceSMD;
