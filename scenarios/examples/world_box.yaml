# Try: raydar world scenarios/examples/world_box.yaml -o /tmp/box
name: world_box
seed: 1
world: { kind: box, length_m: 20, width_m: 10, height_m: 4 }
