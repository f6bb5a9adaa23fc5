"""Classic control tasks: CartPole-v1 for a whole population, bit-identical to gymnasium's."""
