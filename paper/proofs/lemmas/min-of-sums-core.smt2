; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 min-of-sums-core.smt2
; proof: lemmas
; step min-of-sums-core: min(a + A, b + B) >= min(a, b) + min(A, B) (induction on the number of terms gives min_of_sums)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const A Real)
(declare-const B Real)
(declare-const a Real)
(declare-const b Real)
(define-fun goal () Bool (>= (ite (<= (+ a A) (+ b B)) (+ a A) (+ b B))
    (+ (ite (<= a b) a b) (ite (<= A B) A B))))
(assert (not goal))
(check-sat)
