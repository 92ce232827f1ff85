# The demo: a noisy sine wave is sensed, a percept reports each time it crosses a
# level, and a display on the motor path shows the count. Five simulated seconds.
#   selfsim run configs/demo.yaml --stats
description: Example plugins wired through the bus, on the simulated clock
seed: 7

plugins:
  load: [example]

scheduler:
  rate_hz: 100
  clock: sim
  duration_s: 5

components:
  - name: sine
    type: sensor.example_sine
    params: {channel: signal, hz: 0.8, amplitude: 1.0, noise: 0.05}
  - name: threshold
    type: percept.example_threshold
    params: {channel: signal, level: 0.5, hysteresis: 0.1}
  - name: display
    type: actuator.example_counter_display
    params: {channel: signal.crossings}
