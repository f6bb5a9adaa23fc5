"""neat-python 2.0's reproduction with its spawn-count adjustment repaired.

``DefaultReproduction._adjust_spawn_exact`` stops after one pass over the species and then raises
``RuntimeError: Internal error adjusting spawn counts`` although further passes would succeed:
:class:`SpawnFixReproduction` keeps passing until a pass removes nothing and counts how often the
fix changed the outcome. Its own module, below both the INI loader (``config``) and the fast
reproduction (``fast``) that extends it.
"""

from __future__ import annotations

import neat


class SpawnFixReproduction(neat.DefaultReproduction):
    """neat-python's reproduction with the spawn-count adjustment repaired (see module doc)."""

    def __init__(self, config, reporters, stagnation) -> None:
        super().__init__(config, reporters, stagnation)
        self.spawn_fixes = 0

    def _adjust_spawn_exact(self, spawn_amounts, pop_size, min_species_size):
        total = sum(spawn_amounts)
        if total <= pop_size:
            return super()._adjust_spawn_exact(spawn_amounts, pop_size, min_species_size)
        if len(spawn_amounts) * min_species_size > pop_size:
            return super()._adjust_spawn_exact(spawn_amounts, pop_size, min_species_size)
        amounts = list(spawn_amounts)
        order = sorted(range(len(amounts)), key=lambda i: amounts[i], reverse=True)
        remaining, passes = total - pop_size, 0
        while remaining > 0:  # one pass = neat-python's loop; repeat while a pass removes some
            removed = 0
            for idx in order:
                if remaining > 0 and amounts[idx] > min_species_size:
                    amounts[idx] -= 1
                    remaining -= 1
                    removed += 1
            passes += 1
            if removed == 0:
                break
        if passes > 1:
            self.spawn_fixes += 1  # neat-python 2.0 would have raised here
        if sum(amounts) != pop_size:
            raise RuntimeError(f"cannot match pop_size={pop_size} with min_species_size={min_species_size}")
        return amounts
