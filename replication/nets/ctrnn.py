"""Real-vector networks tuned by GA and PSO: a batched CTRNN and a layered feed-forward net.

The genome layout (blocks, bounds, decoding) lives here so that ``algorithms/ga.py`` and
``algorithms/pso.py`` share it by import. Thesis (MSc, "Particle swarm optimization of
artificial neural networks for autonomous robots", Sec. 6.2, Fig. 6.1, Eq. 2.3): a genome is
seven parts, five weight/bias blocks plus the shared time constant tau and the shared gain c of
sigma(x) = tanh(c x).

``network: ctrnn``: 2 inputs -> H fully recurrent hidden units -> 2 output units, all with
    tau x' = -x + tanh(c (sum w x + b)), Euler step dt = 0.01, synchronous (every unit reads the
    previous state); the outputs (in [-1, 1] since dt/tau <= 1) drive the motors.
    Blocks: W_ih (H x n_in), W_hh (H x H), W_ho (n_out x H), b_h (H), b_o (n_out), tau, c.
``network: feedforward``: a layered n_in -> H -> n_out net, y = tanh(c (W_ho tanh(c (W_ih x +
    b_h)) + b_o)); blocks W_ih, W_ho, b_h, b_o, c (no tau: it has no state). Used for XOR.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

WEIGHT_RANGE = (-0.6, 0.6)  # Sec. 6.2 (init) = Table 7.3 range
TAU_RANGE = (0.01, 1.0)  # [dt, 1]
C_RANGE = (0.1, 10.0)
DT = 0.01
NETWORKS = ("ctrnn", "feedforward")


@dataclass(frozen=True)
class Block:
    """One genome part: a weight matrix (rows, cols) cut at a column by crossover, or a scalar
    (``blend``) inherited by a convex blend."""

    name: str
    rows: int
    cols: int
    lo: float
    hi: float
    blend: bool = False

    @property
    def size(self) -> int:
        return self.rows * self.cols


@dataclass(frozen=True)
class Layout:
    """A network's genome: blocks in order, their bounds and what they decode to."""

    network: str
    n_in: int
    hidden: int
    n_out: int
    blocks: tuple[Block, ...]

    @property
    def size(self) -> int:
        return sum(b.size for b in self.blocks)

    def offsets(self) -> dict[str, slice]:
        out, i = {}, 0
        for b in self.blocks:
            out[b.name] = slice(i, i + b.size)
            i += b.size
        return out

    @property
    def lower(self) -> np.ndarray:
        return np.concatenate([np.full(b.size, b.lo) for b in self.blocks])

    @property
    def upper(self) -> np.ndarray:
        return np.concatenate([np.full(b.size, b.hi) for b in self.blocks])

    @property
    def connections(self) -> int:
        """Weights excluding biases (the thesis's size bands: H^2 + 4H for the CTRNN)."""
        return sum(b.size for b in self.blocks if b.name.startswith("W_"))

    @property
    def nodes(self) -> int:
        """Hidden plus output neurons."""
        return self.hidden + self.n_out

    def decode(self, genomes: np.ndarray) -> dict[str, np.ndarray]:
        """Genomes (P, size) -> arrays per block: matrices (P, rows, cols), scalars (P,)."""
        g = np.asarray(genomes, dtype=np.float64)
        out = {}
        for b, (name, sl) in zip(self.blocks, self.offsets().items()):
            v = g[:, sl]
            out[name] = v[:, 0] if b.blend else v.reshape(-1, b.rows, b.cols)
        return out


def layout(network: str, hidden: int, n_in: int, n_out: int) -> Layout:
    """The genome layout of ``network`` ('ctrnn' | 'feedforward') with ``hidden`` units."""
    lo, hi = WEIGHT_RANGE
    if network not in NETWORKS:
        raise ValueError(f"network: unknown {network!r}; known: {', '.join(NETWORKS)}")
    if hidden < 1:
        raise ValueError(f"hidden: need >= 1, got {hidden}")
    mats = [Block("W_ih", hidden, n_in, lo, hi)]
    if network == "ctrnn":
        mats.append(Block("W_hh", hidden, hidden, lo, hi))
    mats += [Block("W_ho", n_out, hidden, lo, hi), Block("b_h", 1, hidden, lo, hi),
             Block("b_o", 1, n_out, lo, hi)]
    if network == "ctrnn":
        mats.append(Block("tau", 1, 1, *TAU_RANGE, blend=True))
    mats.append(Block("c", 1, 1, *C_RANGE, blend=True))
    return Layout(network, n_in, hidden, n_out, tuple(mats))


def random_genomes(lay: Layout, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` genomes uniform in the bounds (Sec. 6.2: weights U[-0.6, 0.6], tau U[dt, 1], c U(0.1, 10))."""
    return rng.uniform(lay.lower, lay.upper, size=(n, lay.size))


class CTRNN:
    """A population of CTRNNs stepped together: ``(P, E, n_in) -> (P, E, n_out)``, one Euler step per call.

    One stacked matmul per step: the state [h, o] is copied into a buffer x = [h, o, inputs, 1] and
    a (P, H + n_out + n_in + 1, H + n_out) matrix maps it to every unit's activation (W_hh and
    W_ih to the hidden units, W_ho to the outputs, the biases from the constant 1, zero rows
    for o, which feeds nothing).
    """

    def __init__(self, genomes: np.ndarray, lay: Layout) -> None:
        p = lay.decode(genomes)
        self.layout = lay
        self.n_individuals = n = p["W_ih"].shape[0]
        h, s = lay.hidden, lay.hidden + lay.n_out
        m = np.zeros((n, s + lay.n_in + 1, s))
        m[:, :h, :h] = np.swapaxes(p["W_hh"], 1, 2)
        m[:, :h, h:] = np.swapaxes(p["W_ho"], 1, 2)
        m[:, s:s + lay.n_in, :h] = np.swapaxes(p["W_ih"], 1, 2)
        m[:, -1, :h] = p["b_h"][:, 0, :]
        m[:, -1, h:] = p["b_o"][:, 0, :]
        self.matrix = m
        self.rate = (DT / np.clip(p["tau"], *TAU_RANGE))[:, None, None]  # dt / tau, (P,1,1)
        self.c = p["c"][:, None, None]
        self.reset(1)

    @classmethod
    def stacked(cls, nets: Sequence[CTRNN]) -> CTRNN:
        """The populations ``nets`` (one layout) as one, individuals in order (lockstep trials):
        each individual keeps its own matmul, so its outputs are the bits it gives alone."""
        if len({net.layout for net in nets}) != 1:
            raise ValueError("CTRNN populations to stack need the same layout")
        return cls._of(nets[0].layout, np.concatenate([net.matrix for net in nets]),
                       np.concatenate([net.rate for net in nets]), np.concatenate([net.c for net in nets]))

    @classmethod
    def _of(cls, lay: Layout, matrix: np.ndarray, rate: np.ndarray, c: np.ndarray) -> CTRNN:
        """A population from its built arrays (``stacked``, ``take``), state zeroed."""
        net = cls.__new__(cls)
        net.layout, net.matrix, net.rate, net.c = lay, matrix, rate, c
        net.n_individuals = matrix.shape[0]
        net.reset(1)
        return net

    def take(self, rows: np.ndarray) -> CTRNN:
        """The individuals ``rows`` only, their states (all episodes) taken along
        (``RowSelectable``: a task drops individuals whose episodes have ended)."""
        net = self._of(self.layout, self.matrix[rows], self.rate[rows], self.c[rows])
        net.state, net.x = self.state[rows], self.x[rows]
        return net

    @property
    def h(self) -> np.ndarray:
        """Hidden states (P, E, H) (a view)."""
        return self.state[..., :self.layout.hidden]

    @property
    def o(self) -> np.ndarray:
        """Output states (P, E, n_out) (a view)."""
        return self.state[..., self.layout.hidden:]

    def reset(self, n_episodes: int, rng: np.random.Generator | None = None) -> None:
        """Zero the state of ``n_episodes`` episodes per individual."""
        self.state = np.zeros((self.n_individuals, n_episodes, self.layout.nodes))  # [h, o], contiguous
        self.x = np.zeros((self.n_individuals, n_episodes, self.layout.nodes + self.layout.n_in + 1))
        self.x[..., -1] = 1.0

    def reset_where(self, mask: np.ndarray) -> None:
        """Zero the state of the episodes where ``mask`` (P, E) is true (a new snapshot)."""
        self.state[mask] = 0.0

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """One synchronous Euler step (Eq. 2.3); returns the output units' new states."""
        s = self.layout.nodes
        self.x[..., :s] = self.state
        self.x[..., s:s + self.layout.n_in] = obs
        a = np.matmul(self.x, self.matrix)  # every unit reads the previous state
        a *= self.c
        np.tanh(a, out=a)
        a -= self.state
        a *= self.rate
        self.state += a
        return self.o.copy()


class Feedforward:
    """A population of layered tanh(c x) nets: ``(P, E, n_in) -> (P, E, n_out)``, stateless."""

    def __init__(self, genomes: np.ndarray, lay: Layout) -> None:
        p = lay.decode(genomes)
        self.layout = lay
        self.n_individuals = p["W_ih"].shape[0]
        self.w_ih_t = np.swapaxes(p["W_ih"], 1, 2)
        self.w_ho_t = np.swapaxes(p["W_ho"], 1, 2)
        self.b_h, self.b_o = p["b_h"], p["b_o"]
        self.c = p["c"][:, None, None]

    def reset(self, n_episodes: int, rng: np.random.Generator | None = None) -> None:
        """Stateless."""

    def reset_where(self, mask: np.ndarray) -> None:
        """Stateless."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        h = np.tanh(self.c * (np.matmul(obs, self.w_ih_t) + self.b_h))
        return np.tanh(self.c * (np.matmul(h, self.w_ho_t) + self.b_o))


def controller(genomes: np.ndarray, lay: Layout) -> CTRNN | Feedforward:
    """The batched controller of ``genomes`` (P, size) under ``lay``."""
    g = np.atleast_2d(np.asarray(genomes, dtype=np.float64))
    return CTRNN(g, lay) if lay.network == "ctrnn" else Feedforward(g, lay)


# What GA and PSO share about the network they tune (imported by both, never copied).
NET_PARAMS_SCHEMA = {
    "network": {"enum": list(NETWORKS)},
    "hidden": {"type": "integer", "minimum": 1, "maximum": 200},
    "pop_size": {"type": "integer", "minimum": 2, "maximum": 100000},
    "target_fitness": {"type": "number"},  # stop (solved) once the best fitness reaches it
}


def check_range(params: dict, key: str, lo: float, hi: float, integer: bool = False) -> None:
    """``ValueError`` naming ``key`` unless ``params[key]`` (if present) is a number in [lo, hi]."""
    if key not in params:
        return
    v = params[key]
    ok_type = isinstance(v, (int, np.integer)) if integer else isinstance(v, (int, float, np.number))
    if isinstance(v, bool) or not ok_type or not (lo <= v <= hi):
        raise ValueError(f"{key}: need a {'integer' if integer else 'number'} in [{lo}, {hi}], got {v!r}")


def check_net_params(params: dict, allowed: set[str]) -> None:
    """Unknown keys and the shared network keys, each failing with a ``ValueError`` naming it."""
    unknown = sorted(set(params) - allowed - set(NET_PARAMS_SCHEMA))
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown parameter")
    if "network" in params and params["network"] not in NETWORKS:
        raise ValueError(f"network: unknown {params['network']!r}; known: {', '.join(NETWORKS)}")
    check_range(params, "hidden", 1, 200, integer=True)
    check_range(params, "pop_size", 2, 100000, integer=True)
    check_range(params, "target_fitness", -1e300, 1e300)


def layout_from_params(params: dict, n_in: int, n_out: int) -> Layout:
    """The layout a method's params ask for (defaults: CTRNN, 5 hidden)."""
    return layout(params.get("network", "ctrnn"), int(params.get("hidden", 5)), n_in, n_out)


def generator_state(rng: np.random.Generator) -> dict:
    """A picklable snapshot of ``rng`` (its bit generator's state)."""
    return {"bit_generator": type(rng.bit_generator).__name__, "state": rng.bit_generator.state}


def generator_from(state: dict) -> np.random.Generator:
    """The Generator saved by :func:`generator_state`, continuing bit for bit."""
    bg = getattr(np.random, state["bit_generator"])()
    bg.state = state["state"]
    return np.random.Generator(bg)


def champion_dict(lay: Layout, genome: np.ndarray, fitness: float) -> dict:
    """JSON-able champion record: what rebuilds it plus the runner's fitness/nodes/connections."""
    return {"fitness": float(fitness), "nodes": lay.nodes, "connections": lay.connections,
            "network": lay.network, "hidden": lay.hidden, "genome": [float(v) for v in genome]}
