"""Encog's compatibility-threshold adjustment on neat-python 2.0's speciation.

neat-python keeps ``compatibility_threshold`` fixed. Encog 3.3, the library behind the
gathering study's NEAT, moves it by a fixed step once per generation to keep the number of
species in a band. The rule, from ``org/encog/ml/ea/species/ThresholdSpeciation.java``
(encog-java-core, tag v3.3 and unchanged at master 06bed74), ``adjustCompatibilityThreshold``,
which ``speciateAndCalculateSpawnLevels`` calls before it assigns a generation's genomes to
species::

    if (maxNumberOfSpecies < 1) return;                       // disabled
    final double thresholdIncrement = 0.01;
    if (species.size() > maxNumberOfSpecies) compatibilityThreshold += thresholdIncrement;
    else if (species.size() < 2)             compatibilityThreshold -= thresholdIncrement;

``species.size()`` is the number of species carried into the speciation (the previous
generation's, less those dropped since). Encog's defaults: ``compatibilityThreshold = 1.0``,
``maxNumberOfSpecies = 40``; the lower bound 2 and the step 0.01 are literals; the threshold
has no floor or ceiling. The study's code (``JNGJAE001/Controller-evolution``,
``NEAT/training/species/NEATSpeciation.java``, Encog 3.3.0) subclasses ``ThresholdSpeciation``
and sets only the starting threshold, 3.0 (Table 3); the band stays Encog's 2-40.

:class:`ThresholdRule` is that rule; :class:`AdjustingThreshold` applies it in front of a
neat-python species set's ``speciate`` (neat-python's own or the exact fast one), so the
partition itself is untouched. The count it reads is ``len(self.species)`` at the call: the
species left by reproduction (neat-python drops stagnant ones there), zero before the first
speciation and after an extinction.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any, ClassVar

import neat


@dataclass(frozen=True)
class ThresholdRule:
    """Encog's rule: one ``step`` up above ``max_species``, one down below ``min_species``."""

    min_species: int = 2  # Encog: the literal 2
    max_species: int = 40  # Encog: maxNumberOfSpecies' default
    step: float = 0.01  # Encog: thresholdIncrement

    def __post_init__(self) -> None:
        if not (isinstance(self.min_species, int) and self.min_species >= 1):
            raise ValueError(f"min_species = {self.min_species!r}: must be an integer >= 1")
        if not (isinstance(self.max_species, int) and self.max_species >= self.min_species):
            raise ValueError(f"max_species = {self.max_species!r}: must be an integer >= "
                             f"min_species ({self.min_species})")
        if not (isinstance(self.step, (int, float)) and math.isfinite(self.step) and self.step > 0):
            raise ValueError(f"step = {self.step!r}: must be a finite number > 0")

    def adjust(self, threshold: float, n_species: int) -> float:
        """The threshold for a speciation that starts with ``n_species`` species."""
        if n_species > self.max_species:
            return threshold + self.step
        if n_species < self.min_species:
            return threshold - self.step
        return threshold


def check_fits(rule: ThresholdRule, pop_size: int, min_size: int) -> None:
    """``ValueError`` unless a speciation with ``max_species + 1`` species can still reproduce.

    neat-python 2.0 keeps at least ``min_size = max(min_species_size, elitism)`` genomes per
    species and raises ``RuntimeError: Configuration conflict`` when the species need more than
    ``pop_size``; Encog instead drops species whose offspring share rounds to zero. The rule
    raises the threshold only once the count exceeds ``max_species``, so that count must fit.
    """
    most = pop_size // min_size
    if (rule.max_species + 1) * min_size > pop_size:
        raise ValueError(
            f"max_species = {rule.max_species}: neat-python keeps at least {min_size} genomes per "
            f"species (max(min_species_size, elitism)), so {pop_size} genomes hold at most {most} "
            f"species; max_species must be at most {most - 1}, so that the rule raises the "
            "threshold while the species still fit")


class AdjustingThreshold:
    """Mixin in front of a neat-python species set: Encog's :class:`ThresholdRule` per speciation.

    The threshold lives in the set's own copy of the species-set config (neat-python's
    ``speciate`` reads ``self.species_set_config.compatibility_threshold``), so the loaded
    config keeps the INI's starting value. :attr:`threshold` is part of the driver's checkpoint.
    """

    rule: ClassVar[ThresholdRule]

    def __init__(self, config: Any, reporters: Any) -> None:
        super().__init__(copy.copy(config), reporters)

    @property
    def threshold(self) -> float:
        """The threshold the last speciation used (the INI's before the first)."""
        return self.species_set_config.compatibility_threshold

    @threshold.setter
    def threshold(self, value: float) -> None:
        self.species_set_config.compatibility_threshold = value

    def speciate(self, config: Any, population: dict, generation: int) -> None:
        """Adjust the threshold from the species carried in, then neat-python's speciation."""
        self.threshold = self.rule.adjust(self.threshold, len(self.species))
        super().speciate(config, population, generation)


def adjusting(base: type[neat.DefaultSpeciesSet], rule: ThresholdRule) -> type[neat.DefaultSpeciesSet]:
    """``base`` (a ``DefaultSpeciesSet`` class) with :class:`AdjustingThreshold` and ``rule``."""
    return type(f"Adjusting{base.__name__}", (AdjustingThreshold, base), {"rule": rule})
