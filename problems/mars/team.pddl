; The paper's three parties (section 2): rovers A and B and the lander C, each an agent
; (`--agents rover-a,rover-b,lander-l`). Rover A samples the rock at w1 and sends its
; analysis; rover B does the same for the soil at w4. Rover A's only road to w1 is the
; one-way road w2-w1, so when the storm blocks it (problems/mars/team-blocked.json) rover A
; cannot recover alone: rover B can fetch the rock and send its analysis (`mars assist`).
; When the lander has also moved to w6, which only w2 sees (team-blocked-moved.json),
; neither rover B nor the lander can help alone, and the team replans: the lander moves
; back into sight and rover B does the rest.
(define (problem mars-team)
  (:domain mars)
  (:objects
    rover-a rover-b - rover
    rover-a-store rover-b-store - store
    lander-l - lander
    dust-storm - storm
    w1 w2 w3 w4 w5 w6 - waypoint)
  (:init
    (at rover-a w2) (store-of rover-a-store rover-a) (empty rover-a-store)
    (at rover-b w4) (store-of rover-b-store rover-b) (empty rover-b-store)
    (at-lander lander-l w5)
    (landing-site w5) (landing-site w6)
    (path w2 w1)
    (path w1 w3) (path w3 w1)
    (path w3 w4) (path w4 w3)
    (path w4 w5) (path w5 w4)
    (visible w1 w5) (visible w3 w5) (visible w4 w5)
    (visible w2 w6)
    (rock-at w1)
    (soil-at w4))
  (:goal (and
    (communicated-rock-data w1)
    (communicated-soil-data w4))))
