; expect 31 6:53 expected '?duration' in '(= ?duration E)'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters (?x) :duration (= ?x 1)
    :condition (at start (p)) :effect (at end (q))))
