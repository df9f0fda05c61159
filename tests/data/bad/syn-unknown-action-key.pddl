; expect 31 7:5 unknown key ':precondtion'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p))
  (:action a :parameters ()
    :precondtion (p) :effect (not (p))))
