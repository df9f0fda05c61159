; expect 31 7:5 a durative action has ':condition', not ':precondition'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :precondition (p) :effect (at end (q))))
