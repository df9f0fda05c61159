; The Mars domain of the paper (section 4): rovers navigate between waypoints, sample rocks
; and soil into their store, and communicate the analyses to a lander in sight.
;
; Modelling choice (why paths and the lander's position are fluents): the reactive planner
; must be able to state "the path w2-w1 is blocked" or "the lander is at w3". A predicate
; that no action changes is static, and a translator compiles static atoms away, so those
; states could not even be written down. Rather than depending on a translator option to
; keep static predicates, the domain gives them to other agents:
;   - the lander can relocate between landing sites (so its position is a state variable);
;   - a dust storm (an agent of its own, type `storm`) can block a path.
; An operator belongs to the agent among its arguments, so the rover's own T'
; (`mars extend --agent rover-a`) never uses the lander's or the storm's actions; they only
; make the atoms fluents. A planner never uses them either: they cost like any action and
; never bring a goal closer, so the paper's three-step plan stays the unique cheapest one:
;   (navigate rover-a w2 w1) (sample-rock rover-a rover-a-store w1)
;   (communicate-rock-data rover-a lander-l w1 w1 w2)
; Visibility stays static (it is geography): the lander moved out of every waypoint's sight
; is the paper's s_9, the case in which the rover needs help.
(define (domain mars)
  (:requirements :strips :typing)
  (:types rover waypoint store lander storm)
  (:predicates
    (at ?r - rover ?w - waypoint)
    (at-lander ?l - lander ?w - waypoint)
    (landing-site ?w - waypoint)
    (path ?from - waypoint ?to - waypoint)
    (visible ?from - waypoint ?to - waypoint)
    (store-of ?s - store ?r - rover)
    (empty ?s - store)
    (full ?s - store)
    (rock-at ?w - waypoint)
    (soil-at ?w - waypoint)
    (have-rock-analysis ?r - rover ?w - waypoint)
    (have-soil-analysis ?r - rover ?w - waypoint)
    (communicated-rock-data ?w - waypoint)
    (communicated-soil-data ?w - waypoint))

  (:action navigate
    :parameters (?r - rover ?from - waypoint ?to - waypoint)
    :precondition (and (at ?r ?from) (path ?from ?to))
    :effect (and (not (at ?r ?from)) (at ?r ?to)))

  (:action sample-rock
    :parameters (?r - rover ?s - store ?w - waypoint)
    :precondition (and (at ?r ?w) (rock-at ?w) (store-of ?s ?r) (empty ?s))
    :effect (and (not (empty ?s)) (full ?s) (not (rock-at ?w)) (have-rock-analysis ?r ?w)))

  (:action sample-soil
    :parameters (?r - rover ?s - store ?w - waypoint)
    :precondition (and (at ?r ?w) (soil-at ?w) (store-of ?s ?r) (empty ?s))
    :effect (and (not (empty ?s)) (full ?s) (not (soil-at ?w)) (have-soil-analysis ?r ?w)))

  (:action drop
    :parameters (?r - rover ?s - store)
    :precondition (and (store-of ?s ?r) (full ?s))
    :effect (and (not (full ?s)) (empty ?s)))

  ; The rover at ?x sends the analysis of the rock from ?p to the lander at ?y.
  (:action communicate-rock-data
    :parameters (?r - rover ?l - lander ?p - waypoint ?x - waypoint ?y - waypoint)
    :precondition (and (at ?r ?x) (at-lander ?l ?y) (visible ?x ?y) (have-rock-analysis ?r ?p))
    :effect (communicated-rock-data ?p))

  (:action communicate-soil-data
    :parameters (?r - rover ?l - lander ?p - waypoint ?x - waypoint ?y - waypoint)
    :precondition (and (at ?r ?x) (at-lander ?l ?y) (visible ?x ?y) (have-soil-analysis ?r ?p))
    :effect (communicated-soil-data ?p))

  ; Another agent's action: only there so that the lander's position is a fluent.
  (:action relocate
    :parameters (?l - lander ?from - waypoint ?to - waypoint)
    :precondition (and (at-lander ?l ?from) (landing-site ?to))
    :effect (and (not (at-lander ?l ?from)) (at-lander ?l ?to)))

  ; The environment's action: only there so that paths are fluents that can be blocked.
  (:action block-path
    :parameters (?s - storm ?from - waypoint ?to - waypoint)
    :precondition (path ?from ?to)
    :effect (not (path ?from ?to))))
