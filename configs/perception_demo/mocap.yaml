# The human's hand from motion capture, reaching towards the button in steps under the
# belief system's max_distance, so it stays one belief, and withdrawing after the press
# (a hand resting on the button would cover it, and the belief system keeps what a hand
# covers: the button and the lock would not age out when the camera goes stale).
objects:
  - {id: human_hand, class: hand, modality: mocap, position: [0.60, 0.30, 0.10]}
changes:
  - {t: 0.8, object: human_hand, position: [0.52, 0.25, 0.08]}
  - {t: 0.9, object: human_hand, position: [0.45, 0.20, 0.05]}
  - {t: 1.0, object: human_hand, position: [0.38, 0.15, 0.03]}
  - {t: 1.1, object: human_hand, position: [0.31, 0.11, 0.02]}
  - {t: 1.6, object: human_hand, position: [0.38, 0.15, 0.05]}
  - {t: 1.7, object: human_hand, position: [0.45, 0.20, 0.08]}
