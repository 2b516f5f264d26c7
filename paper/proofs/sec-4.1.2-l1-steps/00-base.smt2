; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 00-base.smt2
; proof: sec-4.1.2-l1-steps (claims: sec-4.1.2-l1-steps, sec-4.1.2-l1)
; step 00-base: base case: P^0 = P_hat^0 = I, so the distance is 0 = 0 eps_T
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const d Real) ; ||P^t_{s0} - P_hat^t_{s0}||_1
(declare-const eps_T Real) ; eps_T, the L1 transition error of Eq. 4.2
(declare-const t Real) ; the step t >= 0
(assert (= d 0.0)) ; [definition: t = 0]
(assert (= t 0.0)) ; [definition: t = 0]
(define-fun goal () Bool (<= d (* t eps_T)))
(assert (not goal))
(check-sat)
