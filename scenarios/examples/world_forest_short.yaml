# Try: raydar world scenarios/examples/world_forest_short.yaml -o /tmp/forest_short
name: world_forest_short
seed: 1
world: { kind: forest, variant: short }
