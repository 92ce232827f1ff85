# The buttons domain written as a YAML action library; it behaves like actions.buttons.
library: buttons_yaml
conditions:
  button_on:
    parameters: [target]
    met: {object: target, property: lit, equals: true}
  button_unlocked:
    parameters: [target]
    met: {object: target, property: locked, equals: false}
    sub_context:                     # what its segments see
      button: {from: target}
      target: {from: target, relation: lock_of}
segments:
  push_button:
    goal: button_on
    motion: push
    target: target
    target_class: button
    preconditions: [button_unlocked]
    context_generator: {nearest_to_hand: button, radius: 0.15}
  unlock_button:
    goal: button_unlocked
    motion: push
    target: target
    target_class: lock
    context_generator: {nearest_to_hand: lock, radius: 0.15}
