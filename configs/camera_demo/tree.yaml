# The percept tree of configs/camera_demo.yaml: what percept.vision posts (buttons by
# colour, lit or not, and the hand) placed on the table.
percepts:
  - kind: visual
    children:
      - {kind: position, min: [-0.2, -1.0, -0.1], max: [1.4, 1.0, 1.0]}
      - {kind: object_class, name: button}
      - {kind: colour, name: red, h: [340, 20], s: [0.5, 1], v: [0.2, 1], softness: 10}
      - {kind: colour, name: green, h: [90, 150], s: [0.5, 1], v: [0.2, 1], softness: 10}
      - {kind: colour, name: blue, h: [195, 245], s: [0.5, 1], v: [0.2, 1], softness: 10}
      - {kind: lit, name: lit}
      - {kind: hand, agent: human}
