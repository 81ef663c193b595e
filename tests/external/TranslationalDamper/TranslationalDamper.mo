// Source: modelica/ModelicaStandardLibrary, Modelica/Mechanics/Translational/Examples/Damper.mo, with
//   the classes it uses: Components/Mass.mo, Damper.mo, Spring.mo, SpringDamper.mo, Fixed.mo and
//   Interfaces/Flange_a.mo, Flange_b.mo, PartialTwoFlanges.mo, PartialRigid.mo, PartialCompliant.mo,
//   PartialCompliantWithRelativeStates.mo
// Licence: BSD 3-Clause (Modelica Standard Library 4, Modelica Association)
// Changes: the classes gathered in one package TranslationalDamper (standing in for
//   Modelica.Mechanics.Translational) with a small SI package; annotations and Icons.Example
//   removed; the conditional heat port (PartialElementaryConditionalHeatPortWithoutT, off by
//   default) reduced to its lossPower variable. Equations unchanged. The dampers use the relative
//   position s_rel = flange_b.s - flange_a.s and v_rel = der(s_rel) while the masses' s and v are
//   states too: an index-2 DAE that needs index reduction.
package TranslationalDamper
  package SI
    type Position = Real(unit="m");
    type Distance = Real(unit="m", min=0);
    type Length = Real(unit="m");
    type Velocity = Real(unit="m/s");
    type Acceleration = Real(unit="m/s2");
    type Force = Real(unit="N");
    type Mass = Real(unit="kg", min=0);
    type Power = Real(unit="W");
    type TranslationalSpringConstant = Real(unit="N/m");
    type TranslationalDampingConstant = Real(unit="N.s/m");
  end SI;

  package Interfaces
    connector Flange "One-dimensional translational flange"
      SI.Position s "Absolute position of flange";
      flow SI.Force f "Cut force directed into flange";
    end Flange;

    connector Flange_a "One-dimensional translational flange (left, flange axis directed INTO cut plane)"
      extends Flange;
    end Flange_a;

    connector Flange_b "One-dimensional translational flange (right, flange axis directed OUT OF cut plane)"
      extends Flange;
    end Flange_b;

    partial model PartialTwoFlanges "Component with two translational 1D flanges"
      Flange_a flange_a "(left) driving flange (flange axis directed into cut plane, e. g. from left to right)";
      Flange_b flange_b "(right) driven flange (flange axis directed out of cut plane)";
    end PartialTwoFlanges;

    partial model PartialRigid "Rigid connection of two translational 1D flanges"
      SI.Position s "Absolute position of center of component (s = flange_a.s + L/2 = flange_b.s - L/2)";
      parameter SI.Length L(start=0) "Length of component, from left flange to right flange (= flange_b.s - flange_a.s)";
      extends PartialTwoFlanges;
    equation
      flange_a.s = s - L/2;
      flange_b.s = s + L/2;
    end PartialRigid;

    partial model PartialCompliant "Compliant connection of two translational 1D flanges"
      extends PartialTwoFlanges;
      SI.Position s_rel(start=0) "Relative distance (= flange_b.s - flange_a.s)";
      SI.Force f "Force between flanges (positive in direction of flange axis R)";
    equation
      s_rel = flange_b.s - flange_a.s;
      flange_b.f = f;
      flange_a.f = -f;
    end PartialCompliant;

    partial model PartialCompliantWithRelativeStates
      "Base model for the compliant connection of two translational 1-dim. shaft flanges where the relative position and relative velocities are used as states"
      parameter StateSelect stateSelect=StateSelect.prefer "Priority to use s_rel and v_rel as states";
      parameter SI.Distance s_nominal=1e-4 "Nominal value of s_rel (used for scaling)";
      SI.Position s_rel(start=0, stateSelect=stateSelect, nominal=s_nominal) "Relative distance (= flange_b.s - flange_a.s)";
      SI.Velocity v_rel(start=0, stateSelect=stateSelect) "Relative velocity (= der(s_rel))";
      SI.Force f "Forces between flanges (= flange_b.f)";
      extends PartialTwoFlanges;
    equation
      s_rel = flange_b.s - flange_a.s;
      v_rel = der(s_rel);
      flange_b.f = f;
      flange_a.f = -f;
    end PartialCompliantWithRelativeStates;

    partial model PartialElementaryConditionalHeatPortWithoutT
      "Stand-in: the conditional heat port of MSL, switched off (useHeatPort = false)"
      parameter Boolean useHeatPort=false "=true, if heatPort is enabled";
      SI.Power lossPower "Loss power leaving component via heatPort";
    end PartialElementaryConditionalHeatPortWithoutT;
  end Interfaces;

  package Components
    model Fixed "Fixed flange"
      parameter SI.Position s0=0 "Fixed offset position of housing";
      Interfaces.Flange_b flange;
    equation
      flange.s = s0;
    end Fixed;

    model Mass "Sliding mass with inertia"
      parameter SI.Mass m(min=0, start=1) "Mass of the sliding mass";
      parameter StateSelect stateSelect=StateSelect.default "Priority to use s and v as states";
      extends Interfaces.PartialRigid(L=0, s(start=0, stateSelect=stateSelect));
      SI.Velocity v(start=0, stateSelect=stateSelect) "Absolute velocity of component";
      SI.Acceleration a(start=0) "Absolute acceleration of component";
    equation
      v = der(s);
      a = der(v);
      m*a = flange_a.f + flange_b.f;
    end Mass;

    model Damper "Linear 1D translational damper"
      extends Interfaces.PartialCompliantWithRelativeStates;
      parameter SI.TranslationalDampingConstant d(final min=0, start=0) "Damping constant";
      extends Interfaces.PartialElementaryConditionalHeatPortWithoutT;
    equation
      f = d*v_rel;
      lossPower = f*v_rel;
    end Damper;

    model Spring "Linear 1D translational spring"
      extends Interfaces.PartialCompliant;
      parameter SI.TranslationalSpringConstant c(final min=0, start=1) "Spring constant";
      parameter SI.Distance s_rel0=0 "Unstretched spring length";
    equation
      f = c*(s_rel - s_rel0);
    end Spring;

    model SpringDamper "Linear 1D translational spring and damper in parallel"
      extends Interfaces.PartialCompliantWithRelativeStates;
      parameter SI.TranslationalSpringConstant c(final min=0, start=1) "Spring constant";
      parameter SI.TranslationalDampingConstant d(final min=0, start=1) "Damping constant";
      parameter SI.Position s_rel0=0 "Unstretched spring length";
      extends Interfaces.PartialElementaryConditionalHeatPortWithoutT;
    protected
      SI.Force f_c "Spring force";
      SI.Force f_d "Damping force";
    equation
      f_c = c*(s_rel - s_rel0);
      f_d = d*v_rel;
      f = f_c + f_d;
      lossPower = f_d*v_rel;
    end SpringDamper;
  end Components;

  package Examples
    model Damper "Use of damper models"
      Components.Mass mass1(L=1, s(start=3, fixed=true), v(start=10, fixed=true), m=1);
      Components.Damper damper1(d=25);
      Components.Fixed fixed1(s0=4.5);
      Components.Mass mass2(L=1, s(start=3, fixed=true), v(start=10, fixed=true), m=1);
      Components.Damper damper2(d=25);
      Components.Fixed fixed2(s0=4.5);
      Components.Mass mass3(L=1, s(start=3, fixed=true), v(start=10, fixed=true), m=1);
      Components.Fixed fixed3(s0=4.5);
      Components.Spring spring2(s_rel0=1, c=1);
      Components.SpringDamper springDamper3(s_rel0=1, d=25, c=1);
    equation
      connect(mass1.flange_b, damper1.flange_a);
      connect(mass2.flange_b, damper2.flange_a);
      connect(damper2.flange_b, spring2.flange_b);
      connect(damper2.flange_a, spring2.flange_a);
      connect(mass3.flange_b, springDamper3.flange_a);
      connect(damper1.flange_b, fixed1.flange);
      connect(damper2.flange_b, fixed2.flange);
      connect(springDamper3.flange_b, fixed3.flange);
      annotation (experiment(StopTime=1.0, Interval=0.001));
    end Damper;
  end Examples;
end TranslationalDamper;
