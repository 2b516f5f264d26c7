; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 07-vmax-one-state-attained.smt2
; proof: beyond-small-S (claims: beyond-small-S)
; step 07-vmax-one-state-attained: the witness R = (1-gamma) v_max, R_hat = max(0, R - eps_R) attains min(eps_R/(1-gamma), v_max)
; lemmas: bellman_unique, bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V Real) ; V(s)
(declare-const V_MAX Real) ; v_max
(declare-const W Real) ; V_hat(s)
(declare-const eps_R Real) ; reward error
(declare-const gamma Real) ; discount
(declare-const r Real) ; R(s)
(declare-const rh Real) ; R_hat(s)
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (> V_MAX 0.0) (>= eps_R 0.0) (<= eps_R V_MAX))) ; [domain] 0 <= eps_R <= v_max
(assert (and (= V (+ r (* gamma V))) (= W (+ rh (* gamma W))))) ; [lemma: bellman] one state: both models return all mass to it
(assert (let ((a!1 (<= (- (* (- 1.0 gamma) V_MAX) eps_R) 0.0)))
(let ((a!2 (ite a!1 0.0 (- (* (- 1.0 gamma) V_MAX) eps_R))))
  (and (= r (* (- 1.0 gamma) V_MAX)) (= rh a!2))))) ; [definition: the witness]
(define-fun goal () Bool (let ((a!1 (ite (<= (/ eps_R (- 1.0 gamma)) V_MAX)
                (/ eps_R (- 1.0 gamma))
                V_MAX))
      (a!2 (<= (ite (>= (- r rh) 0.0) (- r rh) (- (- r rh))) eps_R)))
  (and (= (- V W) a!1) a!2 (<= V V_MAX) (>= W 0.0))))
(assert (not goal))
(check-sat)
