/* aq_quad_tuning.h -- every tuning constant of the quad stage, once, with
 * the reason for its value.
 *
 * Angles are written in degrees (AQ_QUAD_DEG converts; each converted
 * value is bit-identical to the radian literal the code used before).
 * Several thresholds share a value (0.30, 0.15, 0.05) but not a meaning:
 * each has its own name, so that changing one does not change the
 * others.  The quality targets at the end are what the tests assert and
 * what README.md and docs/tests.md quote.
 */
#ifndef AQ_QUAD_TUNING_H
#define AQ_QUAD_TUNING_H

#define AQ_QUAD_PI 3.14159265358979323846
/* Degrees to radians: (d) * (pi / 180) rounds to the same double as the
 * radian literals it replaces (72, 40, 45, 90, 360 degrees checked). */
#define AQ_QUAD_DEG(d) ((d) * (AQ_QUAD_PI / 180.0))

/* --- quads and corners ------------------------------------------------ */

/* A quad at or below this scaled Jacobian counts as not convex (the
 * driver's repair rounds and final check). */
#define AQ_QUAD_CONVEX_SJ 1e-6
/* Scaled Jacobian at or below which an obtuse corner at a node that
 * cannot move freely (boundary, interface) is refused: about 162.5
 * degrees.  Smoothing cannot open such a corner, and the node wants one
 * more quad. */
#define AQ_QUAD_FLAT_SJ 0.30
/* A corner at such a node at or below this sj is a sliver (refused
 * too, acute or not). */
#define AQ_QUAD_SLIVER_SJ 0.1
/* A quad at or below this is "poor": the clean-up repairs it first and
 * visits it in its first pass; a swap may not make one (unless it
 * repairs a worse quad by at least AQ_QUAD_REPAIR_GAIN). */
#define AQ_QUAD_POOR_SJ 0.05
/* A swap that repairs a poor quad must lift it by more than this. */
#define AQ_QUAD_REPAIR_GAIN 0.05
/* A swap repairing a quad with a flat boundary corner is credited at
 * least this much (smoothing fixes the rest); also the corner bound of
 * the clean-up's square-root-free soundness test (0.06^2 = 0.0036). */
#define AQ_QUAD_REPAIR_SJ 0.06
/* ... but only if the new quad is not worse than this (badly inverted). */
#define AQ_QUAD_REPAIR_FROM_SJ (-0.5)
#define AQ_QUAD_SOUND_SJ2 0.0036

/* --- pairing (aq_quad_front.c, aq_quad_residual.c) --------------------- */

/* Pairs whose quad has a scaled Jacobian at or below this are not formed
 * unless nothing else works (stage 2 fallback). */
#define AQ_QUAD_QMIN 0.15
/* A flip that would leave a corner at or below this sj is not made. */
#define AQ_QUAD_FLIP_CORNER_SJ 0.05
/* An outer edge takes the single-residual template only if its hexagon
 * plan is better than this (else the residual moves on). */
#define AQ_QUAD_OUTER_TMPL_Q 0.2
/* Positions the quality-bounded residual searches visit at most (the
 * fallback searches are unbounded). */
#define AQ_QUAD_BFS_LIMIT 3000

/* Residual movement: the nearest other residual is looked for among
 * this many triangles, the greedy walk towards it takes at most
 * AQ_QUAD_WALK_STEPS steps, a residual gets up to AQ_QUAD_FLIP_ATTEMPTS
 * diagonal flips, the searches with other neighbour orders run up to
 * AQ_QUAD_RETRY_ROUNDS - 1 rounds, and a residual with no other within
 * AQ_QUAD_FAR_HOPS triangles is moved next to an outer edge (the
 * mixed-mesh stage converts it alone). */
#define AQ_QUAD_NEAREST_LIMIT 4096
#define AQ_QUAD_WALK_STEPS 256
#define AQ_QUAD_FLIP_ATTEMPTS 40
#define AQ_QUAD_RETRY_ROUNDS 6
#define AQ_QUAD_FAR_HOPS 16

/* --- narrow tips (aq_quad_tip.c) -------------------------------------- */

/* Wedges at model points up to this angle are opened before pairing: a
 * wedge halved between two quads keeps only sin(angle / 2). */
#define AQ_QUAD_TIP_MAX_ANGLE AQ_QUAD_DEG(40.0)

/* A thin tip with at least this many strip triangles beyond its own (one
 * boundary edge, no interior node) is a ladder (aq_quad_strip.c): its
 * strip is paired in order and the tip is not opened.  Two: one pair
 * beyond the tip already fixes the phase of the ladder. */
#define AQ_QUAD_STRIP_MIN 2
/* ... and a tip under this angle: a thin one, whose strip stays narrower
 * than the spacing far from the tip (at 26 and 34 degrees, in
 * tests/data/models hole_touches_outer and odd_enclosed, the strip is
 * short and the front's pairing better). */
#define AQ_QUAD_STRIP_MAX_ANGLE AQ_QUAD_DEG(10.0)
/* The join along a ladder (aq_quad_strip_join) moves its first and last
 * node this share of the way to the next along the spine: at the edge's
 * middle the tip quad's corner there would be straight; a quarter keeps
 * them apart when the ladder has one quad. */
#define AQ_QUAD_STRIP_SHIFT 0.25
/* ... and at most this share of the crossed edge's length: the corners
 * at the edge's ends are then about 135 degrees (atan(1/2 / share) off
 * straight), under the 162.5-degree limit of a boundary corner however
 * thin the strip. */
#define AQ_QUAD_STRIP_WIDTH_SHIFT 0.5
/* A crossed edge's ends are moved to face each other only on a straight
 * segment that ends at the tip: its end there within this share of the
 * node's distance from the tip (rounding). */
#define AQ_QUAD_STRIP_END_TOL 1e-9
/* The smallest share of its move an interface node of a ladder between
 * two interfaces keeps before it stays where it is (aq_quad_strip.c,
 * cut_moves: halved from the whole move, 1, 1/2, 1/4, 1/8). */
#define AQ_QUAD_STRIP_CUT_MIN 0.125

/* A triangle whose apex, a boundary node, lies nearer the outer or
 * interface edge across than this share of the edge's length is a pinch
 * (aq_quad_pinch.c): the edge is split at the apex's foot.  The pinch of
 * tests/data/models/thin_strip_pinch.aqm is 1.2e-7 (--no-feature-size)
 * and 1.3e-4 of its edge; a sliver of a strip merely thinner than the
 * spacing is far higher (thin_strip_rotated with --no-feature-size: 0.17). */
#define AQ_QUAD_PINCH_FLAT 1e-3
/* ... and this for a model point nearer the edge across than
 * AQ_QUAD_PINCH_SEEN of the model's spacing with no such pinch a
 * triangle away, and for the nodes of the triangles at it (mark_wide in
 * aq_quad_pinch.c): a gap of 1e-2 m under a strip of 0.3 to 1 m with
 * spacing 2.1 is 0.005 of its edge, the side nodes' slivers beside it
 * 0.008 to 0.02; unsplit, 26 of 105 such generated pinches missed the
 * floors with --no-feature-size (22 through the safety net,
 * tests/data/models/pinch_wide_gap_net.aqm).  This limit for every
 * triangle split slivers of 0.009 to 0.019 in strips of 0.3 m with gaps
 * of 1e-3 and 1e-4 m that mesh well unsplit (7 of 210 then under the
 * floors) and changed thin_strip_pinch and river_width_junction_sliver. */
#define AQ_QUAD_PINCH_WIDE 0.02
/* ... with the apex's foot at least this share of the edge from either
 * end (nearer an end, that end is the apex's partner). */
#define AQ_QUAD_PINCH_MARGIN 0.1
/* A model point nearer an edge across than this share of the model's
 * spacing there (before the feature-size limit) is a pinch too where it
 * needs no split, its height over the edge at least AQ_QUAD_PINCH_FLAT of
 * the edge (the limit grades the strip down to the gap: 1e-4 m under a
 * 0.3 to 0.5 m strip with spacing 2.1 is 0.06 to 0.07 of its edge, 5e-5
 * of the spacing): the side nodes around it get their partners across
 * (AQ_QUAD_PINCH_MISMATCH_FLAT) all the same.  A strip's own corner
 * points are far from it (0.4 m under spacing 1.2 to 2.1: 0.085). */
#define AQ_QUAD_PINCH_SEEN 0.01
/* The parity mend of a pinch split (aq_quad_pinch.c) takes an outer edge
 * of a triangle with an interior apex, else of one whose apex is at least
 * this share of the edge above it (not a sliver of a strip). */
#define AQ_QUAD_PINCH_MEND_H 0.3
/* A strip triangle whose apex is nearer its closed edge than this share
 * of the edge is a sliver of a pinch (aq_quad_chain_pair): paired by
 * the front, a zigzag of such slivers gives quads with corners near 0 and
 * 180 degrees that no smoothing opens (their nodes are all on the
 * boundary).  The slivers of a 0.5 m strip under a 3 m spacing
 * (thin_strip_rotated with --no-feature-size) are 0.17 high and mesh as
 * they are; a pinch's are far flatter. */
#define AQ_QUAD_CHAIN_PINCH 0.02
/* ... and this where the mesh has a pinch (aq_quad_pinch_split): the
 * feature-size limit grades the strip down to the gap, its slivers then
 * 0.06 to 0.08 high beside a gap of 1e-4 m, which the front paired and
 * the residual paths re-paired into quads with three nodes on a side
 * (the safety net).  Not in every mesh: the tips of needle_in_square and
 * wedge_1deg_inside_square, paired as chains, got boundary corners of
 * 171.5 and 166.1 degrees (161.6 and 142.8 by the front, the needle's
 * through the safety net). */
#define AQ_QUAD_CHAIN_PINCH_NEAR 0.1
/* Runs shorter than this are left to the front (one pair: a run of
 * slivers between two mismatches next to a pinch, three long in
 * thin_strip_pinch turned to put the pinch at 0.3 of its edge, left its
 * slivers to the front). */
#define AQ_QUAD_CHAIN_MIN 2
/* A side node without a partner across (two slivers' closed edges at it,
 * aq_quad_pinch.c) gets one where both slivers are flatter than this
 * (their apex under this share of their closed edge over it): a run of
 * the chain ends there, and what the front pairs of a strip that thin
 * has corners near 180 degrees (thin_strip_pinch with the pinch at 0.3:
 * a mismatch between slivers of 0.063 next to the pinch's run; with the
 * feature-size limit, where the strip is graded down to the pinch,
 * slivers of 0.18 beside it, the pinch at 0.3 of its edge: 0.1 left
 * them to the front, the safety net). */
#define AQ_QUAD_PINCH_MISMATCH_FLAT 0.3
/* A strip's end: a corner triangle whose two closed edges meet at a
 * corner with at least this sine (30 degrees; a strip's square end is
 * near 90, a thin tip, which aq_quad_strip.c pairs, far under 30) gets
 * the partner of its open edge's extra node (aq_quad_pinch.c). */
#define AQ_QUAD_PINCH_END_SJ 0.5
/* A chain's ladder quads, faced, must reach this (the stage's "good"
 * quads): a trapezoid across a wedge of a few degrees is near 1. */
#define AQ_QUAD_CHAIN_SJ 0.5

/* --- mixed mesh (aq_quad_mixed.c, aq_quad_hex.c) ----------------------- */

/* Template quality (the worst scaled Jacobian of its quads, before
 * smoothing) below which a pair of leftovers keeps its split path. */
#define AQ_QUAD_TMPL_PAIR_QMIN 0.15
/* Quads on the path of a far template at most. */
#define AQ_QUAD_FAR_MAX 12
/* A new boundary node must lie within this share of its edge's length
 * from the edge's middle (a parameter mix-up would put it elsewhere). */
#define AQ_QUAD_MID_NEAR 0.25
/* A hexagon polygon angle above this (2.96 radians, about 169.6
 * degrees: kept in radians, the value the plans were tuned with) must
 * end a chord or a spoke. */
#define AQ_QUAD_HEX_STRAIGHT 2.96
/* Handicaps of the hexagon plans that add nodes: a centre fan (one
 * node) and the double template (two), against a plain chord. */
#define AQ_QUAD_HEX_FAN_COST 0.1
#define AQ_QUAD_HEX_DBL_COST 0.2

/* Rounds of re-splits of quads with a flat boundary corner (each over
 * the quads that exist at its start, so the rounds are bounded). */
#define AQ_QUAD_FLAT_REPAIR_ROUNDS 3

/* --- ring split (aq_quad_ring.c) ------------------------------------- */

/* The ring quads of a split must be better than this (a flat corner's
 * quad), or than the worse of a doublet's two quads and this (a doublet
 * is never valid: any improvement is taken). */
#define AQ_QUAD_RING_NEED 0.02
#define AQ_QUAD_RING_DOUBLET_NEED (-0.9)
/* The split that keeps a narrow model corner whole (aq_quad_ring.c)
 * tries its extra node on a grid of this many steps per side of the
 * corner's parallelogram (then the smoothing and the floor step move it;
 * the junction polygons it is for are one or two quads before it). */
#define AQ_QUAD_RING_KEEP_GRID 10

/* --- clean-up (aq_quad_cleanup.c) ------------------------------------- */

/* Passes of doublets, swaps and collapses at most. */
#define AQ_QUAD_CLEAN_PASSES 8
/* A clean-up with new_sj below this runs after a smoothing: its swaps
 * may walk extra quads and be judged on relaxed positions. */
#define AQ_QUAD_AFTER_SMOOTH_SJ 0.1
/* A swap judged on relaxed positions (relaxed_q) needs its quads at
 * least this good there. */
#define AQ_QUAD_RELAXED_SJ 0.3
/* Jacobi sweeps of the clean-up's relaxed positions. */
#define AQ_QUAD_RELAXED_SWEEPS 3
/* Only nodes at most this many edges from the boundary walk their extra
 * quads: farther walks rarely arrive within the clean-up's passes, and
 * on a large mesh they cost time and quality (on the distorted bench
 * model, without the limit: 70% more time, worst sj 0.704 -> 0.678). */
#define AQ_QUAD_WALK_MAX 4
/* A walk's gain: below any change of the valence cost. */
#define AQ_QUAD_WALK_GAIN 0.25
/* Narrow wedge: under this angle at a node that cannot move, shared by
 * two quads of which the worse is under AQ_QUAD_WEDGE_OLD_Q, the edge
 * between them goes whatever the valences say, if the joined quads
 * reach AQ_QUAD_WEDGE_NEW_Q and gain AQ_QUAD_WEDGE_IMPROVE. */
#define AQ_QUAD_WEDGE_ANGLE AQ_QUAD_DEG(72.0)
#define AQ_QUAD_WEDGE_OLD_Q 0.5
#define AQ_QUAD_WEDGE_NEW_Q 0.3
#define AQ_QUAD_WEDGE_IMPROVE 0.1
/* Gain credited to a repair or a wedge join: above any valence gain. */
#define AQ_QUAD_FORCED_GAIN 20.0
/* A collapse is made only if the quads around the merged node stay
 * above this. */
#define AQ_QUAD_COLLAPSE_SJ 0.1
/* Quads at a node that a collapse handles (its neighbour list must fit;
 * such a node is far from regular anyway). */
#define AQ_QUAD_COLLAPSE_MAX_QUADS 8
/* While the mesh has more nodes than allowed, quads are collapsed only
 * where the quads around stay at this sj or more. */
#define AQ_QUAD_SHED_SJ 0.3

/* --- node splits (aq_quad_split.c) ------------------------------------ */

/* Quads at a node that a split handles. */
#define AQ_QUAD_SPLIT_MAXV 8
/* The quads a split makes must stay above this, with no corner at a
 * boundary node under AQ_QUAD_SPLIT_CORNER_SJ. */
#define AQ_QUAD_SPLIT_MIN_SJ 0.05
#define AQ_QUAD_SPLIT_CORNER_SJ 0.3

/* --- swap sequences (aq_quad_swapseq.c) ------------------------------- */

/* Longest sequence (AQ_QUAD_SEQ_MAX 3): searching first only the domains
 * over 15% irregular, pairs took the largest irregular share of
 * test_quad's random models from 19.9% to 18.3%, sequences of up to
 * three swaps to 15.1%. */
#define AQ_QUAD_SEQ_MAX 3
/* The quads around the moved nodes must be at least AQ_QUAD_SEQ_SJ once
 * relaxed, and their mean at least AQ_QUAD_SEQ_MEAN: with 0.3 and no
 * bound on the mean, the worst sj mean of test_quad's random models fell
 * under 0.90 (0.8995); with 0.4 and 0.8 it stays above 0.91. */
#define AQ_QUAD_SEQ_SJ 0.4
#define AQ_QUAD_SEQ_MEAN 0.8
/* Jacobi sweeps that relax the interior nodes of the changed quads */
#define AQ_QUAD_SEQ_SWEEPS 5
/* Quads at a node that the search handles (a node with more is left). */
#define AQ_QUAD_SEQ_MAXQ 24
/* A sequence goes on only while its cost has risen by less than this
 * (half units; a swap that leaves more is not made, unless it is the
 * last).  A swap changes four valences by one, so 8 would lose nothing;
 * with 4 the search costs a seventh as much on the distorted bench model
 * (irregular 1.4% -> 1.5%), and test_quad's random models end much as
 * with 8 (mean irregular share 9.0% against 8.7%). */
#define AQ_QUAD_SEQ_RISE 4
/* Passes over the irregular nodes at most. */
#define AQ_QUAD_SEQ_PASSES 6
/* Steps (to another corner of a quad at the node) within which a search
 * of swap sequences from a node reads or changes anything.  Each quad
 * changes at most once per pass (a move on a quad an earlier move touched
 * is refused), so a quad's corners now are within 2 steps of its corners
 * at the start of the pass; a swap at a node k steps away reaches k + 6
 * (its quad, the neighbour across, the hexagon), three swaps 18, and the
 * relaxed positions and the quads they look at 2 more: 20.  With a margin,
 * the searches from nodes farther than this from every interface node run
 * for the domains side by side. */
#define AQ_QUAD_SEQ_REACH 24
/* Such searches, between two near an interface, run side by side only
 * when there are at least this many (threads cost tens of microseconds
 * to start). */
#define AQ_QUAD_SEQ_PAR_MIN_UNITS 256

/* --- smoothing (aq_quad_smooth.c) ------------------------------------- */

/* A smoothing move may lower a quad's worst corner down to this. */
#define AQ_SMOOTH_FLOOR 0.6
/* Quads below this get the pattern search on their nodes (0.5 left the
 * worst quads of distorted domains at exactly 0.5; 0.8 lifts them to
 * 0.75 on the distorted benchmark model).  Both values were chosen on
 * that model and the random sweeps of test_quad. */
#define AQ_SMOOTH_POOR 0.8
/* A boundary node slides at most to this share of the parameter span
 * from either neighbour on its segment. */
#define AQ_SMOOTH_SEG_MARGIN 0.15
/* No move may shorten a node's shortest edge below this share of its
 * spacing (the scaled Jacobian does not see an edge shrink to nothing),
 * unless the edge was shorter before. */
#define AQ_SMOOTH_EDGE_FLOOR 0.2
/* Rounds of the pattern search over the poor quads. */
#define AQ_SMOOTH_POOR_ROUNDS 3
/* With threads, a run of smoothing visits between two visits of the
 * shared group is split by domains only when it has at least this many
 * nodes (a pass: well under a microsecond each) or poor quads (a round:
 * a pattern search on each of four nodes, tens of microseconds): a thread
 * costs tens of microseconds to start, more than a short run takes on
 * one. */
#define AQ_SMOOTH_PAR_MIN_NODES 512
#define AQ_SMOOTH_PAR_MIN_QUADS 16

/* --- the driver's schedule (aq_quad.c) -------------------------------- */

/* First clean-up, on unsmoothed positions: a swap may not make a quad
 * under this. */
#define AQ_QUAD_SCHED_FIRST_SJ 0.15
/* Clean-ups after a smoothing: down to quads of sj 0.05 that the next
 * smoothing lifts (on the 203 random models of test_quad the rounds
 * after smoothing cut the models with over 20% irregular interior nodes
 * from 41 to 20). */
#define AQ_QUAD_SCHED_LATER_SJ 0.05
/* Those clean-ups also give back the nodes above this share more than
 * the triangle mesh has: a leftover triangle's template adds several (on
 * the 203 random models the largest growth fell from 5.75% to 1.95%). */
#define AQ_QUAD_SCHED_NODE_GROWTH 0.02
/* Node splits, up to this share more nodes than the triangle mesh; the
 * last clean-up gives back those above AQ_QUAD_SCHED_NODE_GROWTH, by
 * collapses that may add up to AQ_QUAD_SCHED_SHED_LOSS half units of
 * valence cost (one irregular node; a split removes two or more).  On
 * the 203 random models the splits cut the models above 20% irregular
 * from 20 to 7 within a 1.5% budget, and to 4 this way. */
#define AQ_QUAD_SCHED_SPLIT_GROWTH 0.03
#define AQ_QUAD_SCHED_SHED_LOSS 2
/* Smoothing passes around what a late step changed, and of the first
 * smoothing between the clean-ups. */
#define AQ_QUAD_SCHED_LOCAL_PASSES 3
/* Smoothing passes of a repair round when smoothing is off otherwise
 * (a repair round must smooth). */
#define AQ_QUAD_SCHED_REPAIR_PASSES 4
/* Repair rounds at most, before and after the last step (swap
 * sequences): enough for every model of the test sweeps. */
#define AQ_QUAD_SCHED_REPAIRS 4
#define AQ_QUAD_SCHED_REPAIRS_FINAL 6
/* Default smoothing passes (aq_quad_opts_default). */
#define AQ_QUAD_SMOOTH_PASSES 8

/* --- quality targets (asserted by the tests, quoted by the docs) ------- */

/* Over every mesh of a test set: worst scaled Jacobian, worst per-mesh
 * mean, smallest share of quads with sj >= AQ_QUAD_GOOD_SJ, largest
 * interior angle (degrees), largest share of irregular interior nodes,
 * largest node growth over the triangle mesh. */
#define AQ_QUAD_GOOD_SJ 0.5
#define AQ_QUAD_TARGET_SJ_MIN 0.30
#define AQ_QUAD_TARGET_SJ_MEAN 0.90
#define AQ_QUAD_TARGET_GOOD_SHARE 0.98
/* --- untangling smoother (aq_quad_untangle.c) -------------------------- */

/* Sweeps over the nodes around quads still not convex after the repair
 * rounds: each sweep moves every such node once; the well-by-a-corner
 * and close-holes models untangle in a few, the bound only ends a
 * hopeless case. */
#define AQ_QUAD_UNTANGLE_SWEEPS 50
/* First step of a node's pattern search, times its mean edge length: a
 * folded quad is unfolded by moves of about that size. */
#define AQ_QUAD_UNTANGLE_STEP 0.25
/* The search ends when its step has shrunk by this factor (about 2^-20):
 * far below any length the mesh resolves. */
#define AQ_QUAD_UNTANGLE_STOP 1e-6
/* A search that takes this many steps in a row at one step length
 * doubles it again (up to the first step): at a fold that cannot open,
 * the search crept along a ridge by steps of 2^-15 edges, up to 850,000
 * of them at one length (tests/data/models/thin_strip_pinch.aqm, before
 * its pinch was meshed as a ladder: 6 s of untangling before the safety
 * net's split; 7.2 s -> 1.8 s in all).
 * 1024 leaves every example and test model mesh as it was, also with
 * --no-feature-size (64 moved wells_cluster_16's nodes by ulps there). */
#define AQ_QUAD_UNTANGLE_CRAWL 1024
/* Corners below this scaled Jacobian (about 17 degrees from straight or
 * folded) are pushed up by the untangling objective: a folded corner is
 * driven out with a margin, not to just above zero. */
#define AQ_QUAD_UNTANGLE_TARGET 0.3
/* How far the untangler may take a node from where it found it, times
 * the mean edge length of its star then (and never out of the box of
 * its star's other corners): a fold is opened by moves of up to about an
 * edge (half an edge was too little for tests/data/models/wells_cluster_16.aqm
 * with --no-feature-size, which then needed the midpoint split); an
 * unbounded search threw nodes of a hopeless fold up to 1e8 away and out
 * of the domain. */
#define AQ_QUAD_UNTANGLE_REACH 1.0
/* Unfold-then-repair tries after the second start (aq_quad.c): a well
 * cluster by a corner (tests/data/models/wells_cluster_16.aqm) needed
 * two; more did not open the cases still failing. */
#define AQ_QUAD_UNFOLD_TRIES 3
/* --- the safety net (aq_quad.c, aq_quad_net.c) --------------------------- */

/* How far a node may move after the stage, in the frame's units: the
 * frame snaps model points and wells to a grid of 2^-20 (aq_frame.h), and
 * they go back to their exact coordinates, up to 2^-21 away; a corner
 * must keep its turn under twice that. */
#define AQ_QUAD_NET_SNAP 0x1p-20
/* The midpoint split pairs two triangles into one quad (split into four)
 * where that quad's scaled Jacobian reaches this (the stage's "good"
 * quads), else splits each triangle into three: fewer and squarer quads
 * where the triangles allow it. */
#define AQ_QUAD_NET_PAIR_SJ 0.5

#define AQ_QUAD_TARGET_MAX_ANGLE 165.0
#define AQ_QUAD_TARGET_IRREGULAR 0.20
#define AQ_QUAD_TARGET_NODE_GROWTH 0.02

/* --- floor step (aq_quad_floor.c) --------------------------------------- */

/* Quality floor the step works towards: the sj the tests require of a
 * quad without a sharper input corner (issue 20, item 3). */
#define AQ_QUAD_FLOOR_SJ 0.30
/* The corner whose sine is AQ_QUAD_FLOOR_SJ (17.46 degrees): the
 * clean-up's swaps (aq_quad_cleanup.c) leave no part under it of a
 * narrow model corner one quad holds whole, and a model point's corner
 * under twice it, halved between two quads, leaves both under the
 * floor: the ring split (aq_quad_ring.c) does not halve a corner that
 * narrow. */
#define AQ_QUAD_FLOOR_ANGLE asin(AQ_QUAD_FLOOR_SJ)
#define AQ_QUAD_HALVED_FLOOR_ANGLE (2.0 * AQ_QUAD_FLOOR_ANGLE)
/* The floor step after a ladder's join (aq_quad.c) also starts from the
 * quads under this (the smoothing's poor quads, AQ_SMOOTH_POOR): the
 * smoothing leaves a graded ladder's quads near the tip at 0.80 to 0.95
 * (tests/data/models/wedge_1deg: mean sj 0.947; from 0.8: 0.969, the
 * largest boundary corner 135 -> 126.5 degrees).  With more than
 * AQ_QUAD_FLOOR_MAX_POOR of them it starts from AQ_QUAD_FLOOR_SJ's. */
#define AQ_QUAD_FLOOR_LADDER_SJ 0.8
/* An obtuse boundary corner counts as AQ_QUAD_FLOOR_SJ at this angle (a
 * corner over 165 degrees at a boundary or interface node is refused by
 * the same tests), so the search opens such corners too.  (Only in the
 * search's value: a quad whose own sj is under AQ_QUAD_FLOOR_SJ is poor
 * whatever its corners, aq_quad_floor.c.) */
#define AQ_QUAD_FLOOR_BND_DEG 165.0
/* Rings of quads around a poor quad whose nodes move with it: a thin
 * wedge's tip needed the nodes of three quads on each side moved
 * together (one node at a time, the smoother stops where two must move
 * at once). */
#define AQ_QUAD_FLOOR_RINGS 3
/* Sharpness of the soft minimum exp(-k s) summed over the corners: at 60
 * a corner 0.05 above the worst weighs e^-3 of it, so the search lifts
 * the worst few corners together instead of trading one for another. */
#define AQ_QUAD_FLOOR_SOFTMIN 60.0
/* Compass search: first step as a share of the node's shortest edge (or
 * of its room on its segment), halved when a sweep finds no better
 * move, stopped below AQ_QUAD_FLOOR_MIN_STEP of it or after
 * AQ_QUAD_FLOOR_SWEEPS sweeps (the wedges of test_quad_floors settle in
 * under 300). */
#define AQ_QUAD_FLOOR_STEP 0.1
#define AQ_QUAD_FLOOR_MIN_STEP 1e-3
#define AQ_QUAD_FLOOR_SWEEPS 400
/* A node's shortest edge may not shrink below this share of what it was
 * (the sj sees angles only, not an edge collapsing). */
#define AQ_QUAD_FLOOR_EDGE 0.05
/* More poor quads than this: the step is skipped (its cost is per node
 * and sweep; meshes with that many are not thin wedges). */
#define AQ_QUAD_FLOOR_MAX_POOR 500
/* A sliding boundary node keeps this share of its room from either
 * boundary neighbour. */
#define AQ_QUAD_FLOOR_SEG_MARGIN 0.02
/* A quad may end this much under its old value (rounding) and still
 * count as not worse. */
#define AQ_QUAD_FLOOR_SLACK 1e-12

#endif
