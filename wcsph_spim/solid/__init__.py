"""The ES-PIM elastic solid: meshes, smoothing domains and internal forces, the explicit solver, loads."""
