; The paper's Mars domain (domains/mars/domain.pddl) with time: every action takes as long
; as it takes a rover or a lander, from the problem's figures (a drive is the distance over
; the rover's speed), and what must stay true while it runs is said so ("over all"): a rover
; stays where it samples and sends from, the lander stays where it listens, a path stays
; open while a rover drives along it. A rover does one thing at a time (available), a
; lander listens to one rover at a time (channel-free).
;
; As in the classical domain, the lander's relocation and the storm's blocking of a path
; are other agents' actions, there so that those atoms are fluents that can change under a
; rover: a storm that closes w2-w1 while rover A drives it breaks that drive's over-all
; condition, the failure mars repairs.
(define (domain mars-temporal)
  (:requirements :strips :typing :durative-actions :numeric-fluents)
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
    (communicated-soil-data ?w - waypoint)
    (available ?r - rover)
    (channel-free ?l - lander))
  ; Set in the problem only (static): durations are computed from them.
  (:functions
    (distance ?from - waypoint ?to - waypoint)
    (speed ?r - rover)
    (sample-time ?r - rover)
    (transmit-time ?l - lander)
    (relocation-time ?l - lander))

  (:durative-action navigate
    :parameters (?r - rover ?from - waypoint ?to - waypoint)
    :duration (= ?duration (/ (distance ?from ?to) (speed ?r)))
    :condition (and (at start (at ?r ?from)) (at start (available ?r))
                    (over all (path ?from ?to)))
    :effect (and (at start (not (at ?r ?from))) (at start (not (available ?r)))
                 (at end (at ?r ?to)) (at end (available ?r))))

  (:durative-action sample-rock
    :parameters (?r - rover ?s - store ?w - waypoint)
    :duration (= ?duration (sample-time ?r))
    :condition (and (at start (at ?r ?w)) (over all (at ?r ?w)) (at start (available ?r))
                    (at start (rock-at ?w)) (at start (store-of ?s ?r)) (at start (empty ?s)))
    :effect (and (at start (not (available ?r))) (at start (not (empty ?s)))
                 (at end (full ?s)) (at end (not (rock-at ?w)))
                 (at end (have-rock-analysis ?r ?w)) (at end (available ?r))))

  (:durative-action sample-soil
    :parameters (?r - rover ?s - store ?w - waypoint)
    :duration (= ?duration (sample-time ?r))
    :condition (and (at start (at ?r ?w)) (over all (at ?r ?w)) (at start (available ?r))
                    (at start (soil-at ?w)) (at start (store-of ?s ?r)) (at start (empty ?s)))
    :effect (and (at start (not (available ?r))) (at start (not (empty ?s)))
                 (at end (full ?s)) (at end (not (soil-at ?w)))
                 (at end (have-soil-analysis ?r ?w)) (at end (available ?r))))

  (:durative-action drop
    :parameters (?r - rover ?s - store)
    :duration (= ?duration 1)
    :condition (and (at start (store-of ?s ?r)) (at start (full ?s)))
    :effect (and (at end (not (full ?s))) (at end (empty ?s))))

  ; The rover at ?x sends the analysis of the rock from ?p to the lander at ?y: twice the
  ; lander's transmission time (send, then acknowledge).
  (:durative-action communicate-rock-data
    :parameters (?r - rover ?l - lander ?p - waypoint ?x - waypoint ?y - waypoint)
    :duration (= ?duration (* 2 (transmit-time ?l)))
    :condition (and (at start (at ?r ?x)) (over all (at ?r ?x)) (at start (available ?r))
                    (over all (at-lander ?l ?y)) (over all (visible ?x ?y))
                    (at start (have-rock-analysis ?r ?p)) (at start (channel-free ?l)))
    :effect (and (at start (not (available ?r))) (at start (not (channel-free ?l)))
                 (at end (communicated-rock-data ?p))
                 (at end (channel-free ?l)) (at end (available ?r))))

  (:durative-action communicate-soil-data
    :parameters (?r - rover ?l - lander ?p - waypoint ?x - waypoint ?y - waypoint)
    :duration (= ?duration (* 2 (transmit-time ?l)))
    :condition (and (at start (at ?r ?x)) (over all (at ?r ?x)) (at start (available ?r))
                    (over all (at-lander ?l ?y)) (over all (visible ?x ?y))
                    (at start (have-soil-analysis ?r ?p)) (at start (channel-free ?l)))
    :effect (and (at start (not (available ?r))) (at start (not (channel-free ?l)))
                 (at end (communicated-soil-data ?p))
                 (at end (channel-free ?l)) (at end (available ?r))))

  ; Another agent's action: only there so that the lander's position is a fluent.
  (:durative-action relocate
    :parameters (?l - lander ?from - waypoint ?to - waypoint)
    :duration (= ?duration (relocation-time ?l))
    :condition (and (at start (at-lander ?l ?from)) (at start (channel-free ?l))
                    (over all (landing-site ?to)))
    :effect (and (at start (not (at-lander ?l ?from))) (at start (not (channel-free ?l)))
                 (at end (at-lander ?l ?to)) (at end (channel-free ?l))))

  ; The environment's action: only there so that paths are fluents that can be blocked.
  (:durative-action block-path
    :parameters (?s - storm ?from - waypoint ?to - waypoint)
    :duration (= ?duration 1)
    :condition (at start (path ?from ?to))
    :effect (at end (not (path ?from ?to)))))
