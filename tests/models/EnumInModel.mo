// An enumeration type declared inside the model class, its literals used in modifiers,
// in parameter bindings and as array subscripts.
model EnumInModel
  type Options = enumeration(Free, Fixed, Slow);
  model Part
    parameter Options mode = Options.Free;
    parameter Real k = if mode == Options.Fixed then 2 elseif mode == Options.Slow then 0.5 else 1;
    Real x(start = 1, fixed = true);
  equation
    der(x) = -k*x;
  end Part;
  Part p(mode = Options.Fixed);
  Part q(mode = Options.Slow);
  Part r;
  Real w[Options](each start = 1, each fixed = true);
equation
  der(w[Options.Free]) = 0;
  der(w[Options.Fixed]) = -w[Options.Fixed];
  der(w[Options.Slow]) = -3*w[Options.Slow];
end EnumInModel;
