; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-best-linear.smt2
; proof: sec-4.1.3-taylor (claims: sec-4.1.3-taylor)
; step 01-best-linear: no linear bound l_R eps_R + l_T eps_T valid near zero lies below the tangent plane c_R eps_R + c_T eps_T, on any direction (a, b) >= 0
; lemmas: tangent_minimal
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real) ; eps_R direction
(declare-const b Real) ; eps_T direction
(declare-const c_R Real) ; d(tight)/d eps_R at 0
(declare-const c_T Real) ; d(tight)/d eps_T at 0
(declare-const l_R Real) ; coefficient of eps_R in a linear bound
(declare-const l_T Real) ; of eps_T
(assert (and (>= l_R c_R) (>= l_T c_T))) ; [lemma: tangent_minimal] a linear upper bound of a function with value 0 at 0 dominates its first-order terms
(assert (and (>= a 0.0) (>= b 0.0))) ; [domain] a direction of errors
(define-fun goal () Bool (>= (+ (* l_R a) (* l_T b)) (+ (* c_R a) (* c_T b))))
(assert (not goal))
(check-sat)
