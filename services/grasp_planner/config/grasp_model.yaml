# Grasp-success model of the ECE grasp planner (services/grasp_planner/README.md).
# Sources: "the thesis" = ../shared/reference/ece-thesis.txt. Where the thesis gives no
# number, the value is our decision and says so.

# h(|pile|): granular EC alone, a pile on a horizontal surface without walls.
# Sec. 6.2.2: "h(|pile|) was a linear function, and for piles above twenty objects was 100".
# Table 6.2 (real robot, 180 g balls): P(GS) = 0 for a single object, so the line runs from
# (1, 0) to (20, 1): h(5) = 0.21 and h(10) = 0.47 sit close to the measured 0.2 and 0.35.
pile_alone:
  - [1, 0.0]
  - [20, 1.0]

# g(corner angle): granular EC supported by geometric ECs (a wall is a 180 deg corner).
# Fig. 6.9 (18 light tennis balls) orders the cases none < 270 < 180 < 90 deg, with
# Spearman > 0.94, and "a single vertical wall ... provided enough additional forces to
# achieve robust grasping from small piles". Fig. 6.10: the RBO Hand 2 reached 95-100 %
# next to a wall. The text gives no per-angle numbers, so we set 90 deg = 1.0,
# 180 deg = 0.95 (Fig. 6.10 lower bound), 270 deg = 0.90, which keeps Fig. 6.9's order
# against h(18) = 0.89. The planner uses max(g, h(n)): a wall never makes a big pile worse.
supported_by_angle:
  - [90, 1.0]
  - [180, 0.95]
  - [270, 0.90]   # see above: our value, keeps Fig. 6.9 order

# Single objects (cardinality 1), Sec. 7.1: surface grasp (palm down onto the object,
# Sec. 7.1.2) and edge grasp (push a flat object over a table edge, Sec. 7.1.3). The
# thesis reports no success rates for them (it cites Eppner and Brock 2015 and Kappler
# et al. 2010); 0.8 and 0.7 are our estimates, below the wall grasp that Sec. 6.2.1 calls
# robust for single round objects.
single_object:
  surface: 0.8
  edge: 0.7

# Objects at least this heavy use the heavy strategy parameters (0.25 m/s, 25 N; Sec.
# 6.1.4 raised success from 60 % to 85 % for 180 g balls). The thesis only calls 180 g
# heavy against 60 g light; 120 g is our midpoint.
heavy_mass_g: 120

# Object types the model knows. Mass and size are not here: they come from the object
# catalog (common/core/object_catalog.hpp, Table 6.1), the one copy that perception and
# the simulator use too, and a type the catalog lacks is an error. Size is the catalog's
# largest extent along the object's axes: 54 mm for the tennis balls, 50 cylinder, 45
# cube, 80 ticket, and 70 / 68 mm for apple / lime, because the catalog reads Table 6.1's
# apple "r = 70" and lime "r = 49, h = 68" as a width (an earlier copy here said 140 and
# 98 mm). Only the shape class is the grasp model's own: edge grasps need `flat`.
object_types:
  tennis_ball_60g:  {shape: sphere}
  tennis_ball_180g: {shape: sphere}     # sand-filled
  cylinder:         {shape: cylinder}
  cube:             {shape: cube}
  apple:            {shape: irregular}
  lime_net_bag:     {shape: irregular}
  ticket:           {shape: flat}       # Sec. 7.1.3: a handover object (edge grasp)

# f(end-effector, object type): success relative to the reference condition (light
# tennis balls next to a wall with the RBO Hand 2) that h and g describe.
end_effectors:
  rbo_hand2:
    hand_width_m: 0.10        # palm width of the RBO Hand 2 (our measurement estimate)
    finger_length_m: 0.10     # RBO Hand 2 finger length (our estimate; the thesis gives none)
    # Fig. 6.13: success depends on the object/end-effector size ratio; the thesis gives
    # no cut-off. 150 mm admits every catalog object (the largest, the ticket, is 80 mm;
    # it would also admit the 140 mm reading of the apple).
    max_object_size_mm: 150
    multi_object_rate: 0.15   # Sec. 6.1.4: > 1 object in 15 % of 600 successful grasps
    object_factor:
      tennis_ball_60g: 1.0    # Fig. 6.10: the easiest object
      # Fig. 6.10: 95-100 % for round objects with the hand; heavy balls in a corner
      # reached 85 % with the heavy parameters (Sec. 6.1.4): 0.9 between the two.
      tennis_ball_180g: 0.9
      cylinder: 0.95          # Fig. 6.10 (95-100 % for round objects), Fig. 6.11 (>= 80 %)
      cube: 0.45              # Fig. 6.11: mean < 50 % for cubes
      # Table 6.3 (bin picking, wall/corner): R/N = 7.6/4 attempts per item, so about
      # 4/7.6 = 0.53 per attempt against 4/4.3 = 0.93 for light balls: 0.53/0.93 = 0.57.
      apple: 0.57
      # Table 6.3: R/N = 5.6/4, 0.71 per attempt: 0.71/0.93 = 0.77.
      lime_net_bag: 0.77
      ticket: 1.0             # edge grasp of a flat object: single_object.edge applies as is
  shovel:
    hand_width_m: 0.12        # the rigid shovel of Fig. 6.6 (our estimate)
    finger_length_m: 0.12     # shovel blade length (our estimate)
    # Our estimate. With the catalog's sizes every object is below it; the shovel still
    # never takes an apple or a lime because it has no factor for them (factor 0).
    max_object_size_mm: 120
    multi_object_rate: 0.0875 # Sec. 6.1.4: 8.75 % of 160 successful shovel grasps
    object_factor:
      tennis_ball_60g: 0.85   # Fig. 6.10: the real shovel scooped light balls in 85 %
      # Fig. 6.10: "the real shovel can only exploit the EC for light tennis balls"; the
      # text gives no value for the others, 0.1 keeps the planner from choosing them.
      tennis_ball_180g: 0.1
      cylinder: 0.1
      cube: 0.1
