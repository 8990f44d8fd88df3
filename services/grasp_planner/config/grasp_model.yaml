# Grasp-success model of the ECE grasp planner (services/grasp_planner/README.md,
# "Grasp-success model"). Sources: "the thesis" = ../shared/reference/ece-thesis.txt,
# Sec. 6.1 only (Tables 6.1-6.2, Figs. 6.7-6.13). Table 6.3 is NOT an input: it is what the
# model is checked against (grasp_model_bench, README). The figures are described in the
# text in words only; where the text gives an ordering and no number, the value is our
# decision, says so, and is chosen conservatively (low).

# h(n, m): granular EC alone, a pile of n objects of mass m on a horizontal surface.
# h = sigmoid(intercept(m) + log_cardinality * ln n), like Fig. 6.7's fitted logistic
# regression. The thesis planner's "linear, 100 above twenty objects" (Sec. 6.2.2) is not
# what Table 6.2 measured (0.6 at 18), so we fit the data instead.
pile_alone:
  # Binomial maximum likelihood on Table 6.2's P(GS) (180 g balls, no wall, 20 trials per
  # row, Sec. 6.1.3): 0, 0.2, 0.35, 0.65, 0.6 at |Pile| = 1, 5, 10, 14, 18. ln n fits with
  # deviance 1.9 against 5.9 for n (3 dof): decision, ln n. grasp_model_test refits it.
  log_cardinality: 1.774
  # [mass_g, intercept]; probabilities linear in mass between the rows, clamped outside.
  # 60 g: Fig. 6.12 text, no walls: light below heavy, one-sided Fisher p = 0.32. Assuming
  # the test pooled the real piles (|Pile| 5 and 18, 20 trials each: 40 per mass) and the
  # heavy balls scored Table 6.2's 4 + 12 = 16 / 40, p = 0.32 means 13 / 40 light
  # (12 / 40 gives 0.24, 14 / 40 gives 0.41). Same slope; intercept so that
  # h(5) + h(18) = 13 / 20.
  # 180 g: the Table 6.2 fit above. Table 6.2 used the object-centred strategy; Fig. 6.8
  # finds the pile-centred one as good (light, cylinders) or better (heavy): decision, no
  # credit for that.
  intercepts:
    - [60, -4.961]      # light balls, see above
    - [180, -4.462]     # heavy balls, Table 6.2 fit
  # Result: h_60(5, 18, 30) = 0.11, 0.54, 0.75; h_180 = 0.17, 0.66, 0.83.

# g(angle, m): granular EC with a wall (180 deg) or two walls at an angle (Sec. 6.2.2).
# The planner uses max(g, h(n, m)): constraining a pile never makes it worse (Hypothesis 3).
supported:
  # Fig. 6.12's real piles beside walls had |Pile| in {5, 18}; below 5 the thesis has no
  # evidence that a wall helps (decision: conservative, the pile counts as alone).
  min_cardinality: 5
  by_mass:
    - mass_g: 60      # the light tennis ball (Table 6.1)
      by_angle:
        # Fig. 6.9 (18 light balls): none < 270 < 180 < 90 deg, numbers only in the figure.
        - [90, 0.975]   # decision: above the wall (Fig. 6.9), below 1; the midpoint of (0.95, 1.0]
        - [180, 0.95]   # Fig. 6.10 text: the hand reached 95-100 % for round objects by a wall; the low end
        - [270, 0.745]  # decision: between none and 180 (Fig. 6.9): midpoint of h_60(18) = 0.54 and 0.95, rounded down
    - mass_g: 180     # the sand-filled heavy tennis ball (Table 6.1)
      by_angle:
        # Sec. 6.1.4: 18 heavy balls in a corner 60 %, 85 % with the heavy parameters, which
        # the planner uses for objects >= heavy_mass_g.
        - [90, 0.85]    # Sec. 6.1.4, corner, heavy parameters
        - [180, 0.85]   # decision: Fig. 6.10 puts heavy balls by a wall at >= 0.95, but Fig. 6.9 orders wall <= corner: the lower, 0.85
        - [270, 0.74]   # decision: below the light 0.745 (Fig. 6.12: lighter is easier when supported), above h_180(18) = 0.66 (Fig. 6.9)

# Shape, granular strategies only, against a round object of the same mass (what h and g
# describe: tennis balls).
shape_factor:
  sphere: 1.0     # reference
  cylinder: 1.0   # Fig. 6.10 text: 95-100 % for all round objects (cylinders included); Fig. 6.8: as light balls
  # Fig. 6.11 text: mean >= 80 % for balls and cylinders, < 50 % for cubes, so cube / round
  # < 0.5 / 0.8 = 0.63; Fig. 6.10: "poorly". No lower bound: decision 0.5, below the bound.
  cube: 0.5
  # Decision: apples and net bags of limes are not in Sec. 6.1. Fig. 6.11's text: success
  # "shifted down as object roundness decreased"; they are less round than a cylinder and
  # rounder than a cube: the midpoint of 1.0 and 0.5.
  irregular: 0.75
  # Decision: no flat object was grasped from a pile in Sec. 6.1, and it cannot roll into
  # the hand; flat objects get single-object grasps only.
  flat: 0.0

# Hand orientation (Fig. 6.11): alpha = hand vs wall normal / corner bisector, beta = fingers
# vs direction of motion (Sec. 6.1.2). Tried: (alpha, beta) in {(0, 0), (30, -10), (30, 20),
# (45, -20)} deg, piles of 14-20 by a wall.
orientation:
  # Decision: the factor reaches its off-axis value already at the smallest off-axis
  # setting tried (alpha 30 or |beta| 10 deg), linear from (0, 0); conservative.
  full_alpha_deg: 30
  full_beta_deg: 10
  # Beyond the largest settings tried (alpha 45, |beta| 20 deg) the factor is 0: no data.
  # Decision: the sign of alpha does not matter (only positive alpha was tried).
  max_alpha_deg: 45
  max_beta_deg: 20
  off_axis_factor:
    # Fig. 6.11 text: mean >= 0.8 over the four settings for balls and cylinders (piles by
    # a wall). With (0, 0) at g_60(180) = 0.95 the three off-axis ones average 0.8 when
    # the factor is (4 * 0.8 / 0.95 - 1) / 3 = 0.789: the lowest the text allows, 0.79.
    sphere: 0.79
    cylinder: 0.79
    cube: 0.0        # Fig. 6.11 caption: "a wide range of hand orientations, unlike cubes"; decision: none
    irregular: 0.39  # decision: between round and cube, as shape_factor: midpoint, rounded down
    flat: 0.0        # not granular (shape_factor.flat)

# Single objects (cardinality 1), Sec. 7.1: surface grasp (palm down onto the object,
# Sec. 7.1.2) and edge grasp (push a flat object over a table edge, Sec. 7.1.3). The
# thesis reports no success rates for them (it cites Eppner and Brock 2015 and Kappler
# et al. 2010); 0.8 and 0.7 are our estimates, below the wall grasp of piles.
single_object:
  surface: 0.8
  edge: 0.7

# Objects at least this heavy use the heavy strategy parameters (0.25 m/s, 25 N; Sec.
# 6.1.4 raised success from 60 % to 85 % for 180 g balls). The thesis only calls 180 g
# heavy against 60 g light; 120 g is our midpoint.
heavy_mass_g: 120

# Candidates whose success probabilities differ by less than this rank as equals, ordered
# by fewer steps, then by larger margin to walls (README.md "Search"). Decision: the finest
# step in the data is one trial of 20 (0.05, Sec. 6.1.3); a fifth of it absorbs geometry
# noise (0.005 deg of corner angle moves g by 1e-6) while every difference the data resolve
# still decides.
probability_tolerance: 0.01

# Object types the model knows. Mass and size are not here: they come from the object
# catalog (common/core/object_catalog.hpp, Table 6.1), the one copy that perception and
# the simulator use too, and a type the catalog lacks is an error. Size is the catalog's
# largest extent along the object's axes: 54 mm for the tennis balls, 50 cylinder, 45
# cube, 80 ticket, and 70 / 68 mm for apple / lime (the catalog reads Table 6.1's apple
# "r = 70" and lime "r = 49, h = 68" as a width). Only the shape class is the grasp
# model's own: edge grasps need `flat`.
object_types:
  tennis_ball_60g:  {shape: sphere}
  tennis_ball_180g: {shape: sphere}     # sand-filled
  cylinder:         {shape: cylinder}
  cube:             {shape: cube}
  apple:            {shape: irregular}
  lime_net_bag:     {shape: irregular}
  ticket:           {shape: flat}       # Sec. 7.1.3: a handover object (edge grasp)

end_effectors:
  rbo_hand2:
    hand_width_m: 0.10        # palm width of the RBO Hand 2 (our measurement estimate)
    finger_length_m: 0.10     # RBO Hand 2 finger length (our estimate; the thesis gives none)
    multi_object_rate: 0.15   # Sec. 6.1.4: > 1 object in 15 % of 600 successful grasps
    # Fig. 6.13: success depends on object size / end-effector size; the text gives no
    # direction or number. Decision: no change up to the largest ratio the hand grasped in
    # Sec. 6.1 (54 mm balls / 0.10 m palm = 0.54), then linear to 0 for an object as wide
    # as the palm (it cannot roll into it; Hypotheses 1-3 assume objects that fit).
    size_ratio:
      - [0.54, 1.0]
      - [1.0, 0.0]
    # f(ee, type): this end-effector against the RBO Hand 2, the reference of h, g and the
    # factors above; 1 for every type the hand takes.
    object_factor:
      tennis_ball_60g: 1.0    # the reference itself
      tennis_ball_180g: 1.0   # the reference itself
      cylinder: 1.0           # the reference itself
      cube: 1.0               # the reference itself
      apple: 1.0              # the reference itself
      lime_net_bag: 1.0       # the reference itself
      ticket: 1.0             # edge grasp of a flat object (Sec. 7.1.3)
  shovel:
    hand_width_m: 0.12        # the rigid shovel of Fig. 6.6 (our estimate)
    finger_length_m: 0.12     # shovel blade length (our estimate)
    multi_object_rate: 0.0875 # Sec. 6.1.4: 8.75 % of 160 successful shovel grasps
    # As for the hand: flat up to what the shovel scooped (54 mm / 0.12 m = 0.45), 0 at 1.
    size_ratio:
      - [0.45, 1.0]
      - [1.0, 0.0]
    object_factor:
      # Fig. 6.10 text: the shovel scooped light balls by a wall in 85 % where the hand got
      # 95 % (g_60(180)): 0.85 / 0.95. "The real shovel can only exploit the EC for light
      # tennis balls": every other type is left out, factor 0.
      tennis_ball_60g: 0.895
