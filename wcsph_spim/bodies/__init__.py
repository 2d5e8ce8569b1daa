"""Bodies: geometry into dummy particles, and the motions that move them."""
