// connect() inside for-loops over an array of components: N resistors in series discharge
// a capacitor, v = v0 exp(-t/(N R C)) (a linear algebraic system for the chain).
package ResistorChain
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
    Real v(start = 1, fixed = true);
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

  model Chain
    parameter Integer N = 4;
    Resistor r[N](each R = 0.5);
    Capacitor c(C = 2, v(start = 3));
    Ground g;
  equation
    for k in 1:N - 1 loop
      connect(r[k].n, r[k + 1].p);
    end for;
    connect(c.p, r[1].p);
    connect(r[N].n, g.p);
    connect(c.n, g.p);
  end Chain;
end ResistorChain;
