// Source: mtiller/ModelicaBook, ModelicaByExample/Components/Rotational/Examples/SMD.mo, with
//   Components/Inertia.mo, Components/Ground.mo, Interfaces/TwoFlange.mo and the spring and
//   damper of VerboseApproach/Spring.mo and VerboseApproach/Damper.mo
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: the classes gathered in one package; Modelica.SIunits types and the rotational flange
//   connectors of MSL replaced by small stand-ins; annotations removed. The example's
//   Components.Spring/Damper are not in the stored copy of the repository, so the book's
//   "verbose" Spring and Damper (the same equations without inheritance) stand in for them.
//   Equations unchanged. The damper's tau = d*der(phi_rel) differentiates the relative angle
//   while the inertias' angles are states: index reduction.
package RotationalSMD
  package SI
    type Angle = Real(unit="rad");
    type AngularVelocity = Real(unit="rad/s");
    type Torque = Real(unit="N.m");
    type Inertia = Real(unit="kg.m2");
    type RotationalSpringConstant = Real(unit="N.m/rad");
    type RotationalDampingConstant = Real(unit="N.m.s/rad");
  end SI;

  package Interfaces
    connector Flange_a "Stand-in for Modelica.Mechanics.Rotational.Interfaces.Flange_a"
      SI.Angle phi;
      flow SI.Torque tau;
    end Flange_a;

    connector Flange_b "Stand-in for Modelica.Mechanics.Rotational.Interfaces.Flange_b"
      SI.Angle phi;
      flow SI.Torque tau;
    end Flange_b;

    partial model TwoFlange
      "Definition of a partial rotational component with two flanges"
      Flange_a flange_a;
      Flange_b flange_b;
    protected
      SI.Angle phi_rel;
    equation
      phi_rel = flange_a.phi-flange_b.phi;
    end TwoFlange;
  end Interfaces;

  package Components
    model Inertia "A rotational inertia model"
      parameter SI.Inertia J;
      extends Interfaces.TwoFlange;
      SI.AngularVelocity w "Angular Velocity";
      SI.Angle phi "Angle";
    equation
      phi = flange_a.phi;
      w = der(flange_a.phi) "velocity of inertia";
      phi_rel = 0 "inertia is rigid";
      J*der(w) = flange_a.tau + flange_b.tau
        "Conservation of angular momentum with storage";
    end Inertia;

    model Ground "Mechanical ground"
      Interfaces.Flange_a flange_a;
    equation
      flange_a.phi = 0;
    end Ground;

    model Spring "Rotational spring without inheritance"
      parameter SI.RotationalSpringConstant c;
      Interfaces.Flange_a flange_a;
      Interfaces.Flange_b flange_b;
    protected
      SI.Angle phi_rel;
      SI.Torque tau;
    equation
      // Variables
      phi_rel = flange_a.phi-flange_b.phi;
      tau = flange_a.tau;

      // No storage of angular momentum
      flange_a.tau + flange_b.tau = 0;

      // Hooke's law
      tau = c*phi_rel;
    end Spring;

    model Damper "Rotational damper without inheritance"
      parameter SI.RotationalDampingConstant d;
      Interfaces.Flange_a flange_a;
      Interfaces.Flange_b flange_b;
    protected
      SI.Angle phi_rel;
      SI.Torque tau;
    equation
      // Variables
      phi_rel = flange_a.phi-flange_b.phi;
      tau = flange_a.tau;

      // No storage of angular momentum
      flange_a.tau + flange_b.tau = 0;

      // Damping relationship
      tau = d*der(phi_rel);
    end Damper;
  end Components;

  package Examples
    model SMD
      Components.Ground ground;
      Components.Damper damper2(d=1);
      Components.Spring spring2(c=5);
      Components.Inertia inertia2(
        J=1,
        phi(fixed=true, start=1),
        w(fixed=true, start=0));
      Components.Damper damper1(d=0.2);
      Components.Spring spring1(c=11);
      Components.Inertia inertia1(
        J=0.4,
        phi(fixed=true, start=0),
        w(fixed=true, start=0));
    equation
      connect(ground.flange_a, damper2.flange_b);
      connect(ground.flange_a, spring2.flange_b);
      connect(damper2.flange_a, inertia2.flange_b);
      connect(spring2.flange_a, inertia2.flange_b);
      connect(inertia2.flange_a, damper1.flange_b);
      connect(inertia2.flange_a, spring1.flange_b);
      connect(damper1.flange_a, inertia1.flange_b);
      connect(spring1.flange_a, inertia1.flange_b);
    end SMD;
  end Examples;
end RotationalSMD;
