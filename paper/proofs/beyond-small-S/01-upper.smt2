; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-upper.smt2
; proof: beyond-small-S (claims: beyond-small-S)
; step 01-upper: with one state transitions cannot differ, and |V - V_hat| = |R - R_hat|/(1-gamma) <= eps_R/(1-gamma)
; lemmas: bellman_unique, bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V Real) ; V(s)
(declare-const W Real) ; V_hat(s)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; L1 transition error
(declare-const gamma Real) ; discount
(declare-const r Real) ; R(s)
(declare-const rh Real) ; R_hat(s)
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1
(assert (and (= V (+ r (* gamma V))) (= W (+ rh (* gamma W))))) ; [lemma: bellman] one state: both models return all mass to it
(assert (<= (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) eps_R)) ; [premise: Eq. 4.3]
(define-fun goal () Bool (<= (ite (>= (- V W) 0.0) (- V W) (- (- V W))) (/ eps_R (- 1.0 gamma))))
(assert (not goal))
(check-sat)
