; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-s-x-entry.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 02-s-x-entry: first display: |P_{s,s_x} - P_hat_{s,s_x}| <= sum_{s' != s_x, s} |P_{s,s'} - P_hat_{s,s'}| (the diagonal is zero by construction)
; lemmas: abs_sum
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const mP Real) ; sum_{s' in S} P^o_{s,s'}
(declare-const mPh Real) ; sum_{s' in S} P^o_hat_{s,s'}
(declare-const off Real) ; sum_{s' in S} |P^o_{s,s'} - P^o_hat_{s,s'}| (the diagonal term is 0)
(declare-const x Real) ; P^o_{s,s_x}
(declare-const xh Real) ; P^o_hat_{s,s_x}
(assert (= x (- gamma mP))) ; [definition: P_{s,s_x} = gamma - sum_{s' != s_x} P_{s,s'}]
(assert (= xh (- gamma mPh))) ; [definition: the same for the estimate]
(assert (and (<= (- mPh mP) off) (<= (- mP mPh) off))) ; [lemma: abs_sum] |sum_{s'} (P_hat - P)| <= sum_{s'} |P - P_hat|, the s' = s term being |0 - 0|
(assert (>= off 0.0)) ; [premise: B.3] P_{s,s} = P_hat_{s,s} = 0
(define-fun goal () Bool (<= (ite (>= (- x xh) 0.0) (- x xh) (- xh x)) off))
(assert (not goal))
(check-sat)
