# The percept tree of configs/perception_demo.yaml: modality gates at the top, then
# what is placed, its class, colour and lit state.
percepts:
  - kind: visual
    children:
      - {kind: position, min: [-2, -2, -1], max: [2, 2, 2]}
      - {kind: object_class, name: button}
      - {kind: object_class, name: lock}
      - {kind: object_class, name: block}
      - {kind: colour, name: red, h: [340, 20], s: [0.4, 1], v: [0.3, 1], softness: 10}
      - {kind: colour, name: blue, h: [200, 260], s: [0.4, 1], v: [0.3, 1], softness: 10}
      - {kind: lit, name: lit}
  - kind: mocap
    children:
      - {kind: hand, agent: human}
