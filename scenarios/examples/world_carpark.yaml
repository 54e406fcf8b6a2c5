# Try: raydar world scenarios/examples/world_carpark.yaml -o /tmp/carpark
name: world_carpark
seed: 1
world: { kind: carpark }
