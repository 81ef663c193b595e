// RC ladder built with connect() in a for-loop; solution by the matrix exponential.
package RCLadder
  connector Pin
    Real v;
    flow Real i;
  end Pin;

  model Resistor
    parameter Real R = 1;
    Pin p, n;
  equation
    p.v - n.v = R*p.i;
    p.i + n.i = 0;
  end Resistor;

  model Capacitor
    parameter Real C = 1;
    Pin p, n;
    Real v(start = 0, fixed = true);
  equation
    v = p.v - n.v;
    C*der(v) = p.i;
    p.i + n.i = 0;
  end Capacitor;

  model Ground
    Pin p;
  equation
    p.v = 0;
  end Ground;

  model Source "constant voltage source"
    parameter Real V = 1;
    Pin p, n;
  equation
    p.v - n.v = V;
    p.i + n.i = 0;
  end Source;

  model Ladder
    parameter Integer N = 3;
    Source src(V = 2);
    Resistor r[N](R = {1, 2, 3});
    Capacitor c[N](each C = 0.5, v(start = {0.1, 0.2, 0.3}));
    Ground g;
  equation
    connect(src.n, g.p);
    connect(src.p, r[1].p);
    for k in 1:N loop
      connect(r[k].n, c[k].p);
      connect(c[k].n, g.p);
    end for;
    for k in 1:N - 1 loop
      connect(r[k].n, r[k + 1].p);
    end for;
  end Ladder;
end RCLadder;
