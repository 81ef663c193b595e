// Source: mtiller/ModelicaBook, ModelicaByExample/Components/LotkaVolterra/Examples/ClassicLotkaVolterra.mo, Components/RegionalPopulation.mo, Predation.mo,
//   Reproduction.mo, Starvation.mo, Interfaces/Species.mo, Interaction.mo, SinkOrSource.mo
// Licence: MIT (the ModelicaByExample library, see LICENSE.md of mtiller/ModelicaBook)
// Changes: the classes gathered in one package LotkaVolterraComponents (for ModelicaByExample.Components.LotkaVolterra,
//   so full names start with LotkaVolterraComponents.); annotations removed. Equations unchanged. The enumeration
//   InitializationOptions is declared inside RegionalPopulation and its literals are used in modifiers.
package LotkaVolterraComponents
  package Interfaces
    connector Species "Used to represent the population of a specific species"
      Real population "Animal population";
      flow Real rate "Flows that affect animal population";
    end Species;

    partial model Interaction "Used to describe interactions between two species"
      Species a "Species A";
      Species b "Species B";
    protected
      Real a_growth "Growth in population of species A (if positive)";
      Real a_decline "Decline in population of species A (if positive)";
      Real b_growth "Growth in population of species B (if positive)";
      Real b_decline "Decline in population of species B (if positive)";
    equation
      a_decline = -a_growth;
      a.rate = a_decline;
      b_decline = -b_growth;
      b.rate = b_decline;
    end Interaction;

    partial model SinkOrSource "Used to describe single species effects"
      Species species;
    protected
      Real growth "Growth in the population (if positive)";
      Real decline "Decline in the population (if positive)";
    equation
      decline = -growth;
      species.rate = decline;
    end SinkOrSource;
  end Interfaces;

  package Components
    model RegionalPopulation "Population of animals in a specific region"
      encapsulated type InitializationOptions = enumeration(
          Free "No initial conditions",
          FixedPopulation "Specify initial population",
          SteadyState "Population initially in steady state");
      parameter InitializationOptions init=InitializationOptions.Free;
      parameter Real initial_population;
      Interfaces.Species species;
    public
      Real population(start=10) = species.population "Population in this region";
    initial equation
      if init==InitializationOptions.FixedPopulation then
        population = initial_population;
      elseif init==InitializationOptions.SteadyState then
        der(population) = 0;
      else
      end if;
    equation
      der(population) = species.rate;
      assert(population>=0, "Population must be greater than or equal to zero");
    end RegionalPopulation;

    model Predation "Model of predation"
      extends Interfaces.Interaction;
      parameter Real beta "Prey (Species A) consumed";
      parameter Real delta "Predators (Species B) fed";
    equation
      b_growth = delta*a.population*b.population;
      a_decline = beta*a.population*b.population;
    end Predation;

    model Reproduction "Model of reproduction"
      extends Interfaces.SinkOrSource;
      parameter Real alpha "Birth rate proportionality constant";
    equation
      growth = alpha*species.population "Growth is proporational to population";
    end Reproduction;

    model Starvation "Model of starvation"
      extends Interfaces.SinkOrSource;
      parameter Real gamma "Starvation coefficient";
    equation
      decline = gamma*species.population
        "Decline is proporational to population (competition)";
    end Starvation;
  end Components;

  package Examples
    model ClassicLotkaVolterra "Includes reproduction, starvation and predation"
      Components.RegionalPopulation rabbits(init=LotkaVolterraComponents.Components.RegionalPopulation.InitializationOptions.FixedPopulation,
          initial_population=10);
      Components.Reproduction reproduction(alpha=0.1) "Reproduction of rabbits";
      Components.RegionalPopulation foxes(init=LotkaVolterraComponents.Components.RegionalPopulation.InitializationOptions.FixedPopulation,
          initial_population=10);
      Components.Starvation fox_starvation(gamma=0.4) "Starvation of foxes";
      Components.Predation fox_predation(beta=0.02, delta=0.02)
        "Foxes eating rabbits";
    equation
      connect(reproduction.species, rabbits.species);
      connect(fox_predation.a, rabbits.species);
      connect(fox_starvation.species, foxes.species);
      connect(foxes.species, fox_predation.b);
    end ClassicLotkaVolterra;
  end Examples;
end LotkaVolterraComponents;
