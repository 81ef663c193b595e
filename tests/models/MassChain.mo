// A hanging chain of N point masses joined by elastic links (tension k (l - l0) plus damping
// of the relative velocity), fixed at the origin, its free end pulled by an input force:
// 4 N states, each mass coupled to its two neighbours (the sparse LU of Co-Simulation).
model MassChain
  parameter Integer N = 50;
  parameter Real m = 0.02 "mass of each point";
  parameter Real k = 500 "link stiffness";
  parameter Real d = 0.05 "link damping";
  parameter Real l0 = 0.02 "unstretched link length";
  parameter Real g = 9.81;
  input Real Fx(start = 0.5) "horizontal force on the free end";
  output Real xEnd;
  output Real yEnd;
  Real x[N](start = {i*l0 for i in 1:N}, each fixed = true);
  Real y[N](each start = 0, each fixed = true);
  Real vx[N](each start = 0, each fixed = true);
  Real vy[N](each start = 0, each fixed = true);
  Real l[N] "length of link i (ends at mass i)";
  Real Tx[N];
  Real Ty[N] "force of link i on mass i - 1 (minus: on mass i)";
equation
  l[1] = sqrt(x[1]^2 + y[1]^2);
  Tx[1] = k*(l[1] - l0)/l[1]*x[1] + d*vx[1];
  Ty[1] = k*(l[1] - l0)/l[1]*y[1] + d*vy[1];
  for i in 2:N loop
    l[i] = sqrt((x[i] - x[i - 1])^2 + (y[i] - y[i - 1])^2);
    Tx[i] = k*(l[i] - l0)/l[i]*(x[i] - x[i - 1]) + d*(vx[i] - vx[i - 1]);
    Ty[i] = k*(l[i] - l0)/l[i]*(y[i] - y[i - 1]) + d*(vy[i] - vy[i - 1]);
  end for;
  der(x) = vx;
  der(y) = vy;
  for i in 1:N - 1 loop
    m*der(vx[i]) = Tx[i + 1] - Tx[i];
    m*der(vy[i]) = Ty[i + 1] - Ty[i] - m*g;
  end for;
  m*der(vx[N]) = Fx - Tx[N];
  m*der(vy[N]) = -Ty[N] - m*g;
  xEnd = x[N];
  yEnd = y[N];
end MassChain;
