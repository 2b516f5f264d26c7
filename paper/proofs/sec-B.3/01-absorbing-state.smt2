; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-absorbing-state.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 01-absorbing-state: adding s_x: every augmented row has mass gamma
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const mP Real) ; sum_{s' in S} P^o_{s,s'}
(declare-const mPh Real) ; sum_{s' in S} P^o_hat_{s,s'}
(declare-const x Real) ; P^o_{s,s_x}
(declare-const xh Real) ; P^o_hat_{s,s_x}
(assert (= x (- gamma mP))) ; [definition: P_{s,s_x} = gamma - sum_{s' != s_x} P_{s,s'}]
(assert (= xh (- gamma mPh))) ; [definition: the same for the estimate]
(define-fun goal () Bool (and (= (+ mP x) gamma) (= (+ mPh xh) gamma)))
(assert (not goal))
(check-sat)
