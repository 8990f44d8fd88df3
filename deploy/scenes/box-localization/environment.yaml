# box-localization (thesis Sec. 4.3.3, Fig. 4.9): a box on the table in front of the hand,
# 0.10 m wide, its front face 0.20 m ahead of the fingertips at the start. The table is not
# modelled: the hand moves parallel to it and never touches it.
obstacles:
  - {name: box, type: box, position: [0.0, 0.34, 0.0], size: [0.10, 0.08, 0.10]}
