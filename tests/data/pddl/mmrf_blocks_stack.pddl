; Stack green on red starting from three blocks on the table.
(define (problem mmrf-blocks-stack)
  (:domain mmrf-blocks)
  (:objects red green blue - block
            left - region)
  (:init (hand-empty) (on-table red) (on-table green) (on-table blue))
  (:goal (and (on green red) (hand-empty))))
