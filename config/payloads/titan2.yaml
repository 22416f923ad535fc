payload:
  mass: 21.41
  com: [0.0, 0.0, 0.0]
  frame: tool0
